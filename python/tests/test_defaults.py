"""One source of truth for every option default: the library's request
structs. `heliswim.defaults()` reads them; the CLI's `--help`, the Python
signatures and the type stubs must show the same values, field by field."""

import ast
import inspect
import pathlib
import re
import subprocess

import pytest

import heliswim as hs
from conftest import ROOT, cli_path

DEFAULTS = hs.defaults()
# Commands whose Python function has another name (or none: CLI only).
PYTHON_NAME = {"hi_study": None, "validate": None, "table3": None}
# Options that are arguments of a Python call but not its keywords (paths
# the Python functions do not write, e.g. the CLI's --out-dir of hi-study).
# `sweep --max-cases` runs a journaled sweep in chunks; a Python sweep has no
# journal (it returns its columns), so it has no such keyword.
CLI_ONLY = {"sweep": {"max_cases"}}


# Commands that are subcommands on the CLI.
CLI_COMMAND = {"wall_table": ["wall-table", "build"], "wall_table_validate": ["wall-table", "validate"]}


def help_blocks(command):
    """`{flag: text}` of `heliswim COMMAND --help` (the long help)."""
    words = CLI_COMMAND.get(command, [command.replace("_", "-")])
    text = subprocess.run([cli_path(), *words, "--help"], capture_output=True, text=True, check=True).stdout
    blocks, flag = {}, None
    for line in text.splitlines():
        m = re.match(r"^\s+(?:-\w, )?--([\w-]+)", line)
        if m:
            flag = m.group(1)
            blocks[flag] = line
        elif flag is not None:
            blocks[flag] += "\n" + line
    return blocks


def same(shown, value):
    """A `[default: …]` string of clap against the struct's value."""
    if isinstance(value, bool):
        return shown == str(value).lower()
    if isinstance(value, (int, float)):
        return float(shown) == float(value)
    if isinstance(value, list):
        return shown.split() == [str(v) for v in value]
    return shown == str(value)


@pytest.mark.parametrize("command", sorted(DEFAULTS))
def test_cli_defaults_are_the_structs(command):
    blocks = help_blocks(command)
    for field, value in DEFAULTS[command].items():
        flag = field.replace("_", "-")
        assert flag in blocks, f"{command}: no --{flag} (options: {sorted(blocks)})"
        shown = re.search(r"\[default: ([^\]]*)\]", blocks[flag])
        if value is None or value is False or value == []:
            # No default shown: absent, off, or all (clap shows nothing).
            assert shown is None or same(shown.group(1), value), f"{command} --{flag}: {shown.group(1)}"
        else:
            assert shown is not None, f"{command} --{flag}: the CLI shows no default, the struct says {value!r}"
            assert same(shown.group(1), value), f"{command} --{flag}: CLI {shown.group(1)!r}, struct {value!r}"


@pytest.mark.parametrize("command", sorted(c for c in DEFAULTS if PYTHON_NAME.get(c, c)))
def test_python_defaults_are_the_structs(command):
    name = PYTHON_NAME.get(command, command)
    params = inspect.signature(getattr(hs, name)).parameters
    for field, value in DEFAULTS[command].items():
        if field in CLI_ONLY.get(command, ()) or field == "channel_length":
            continue  # the CLI's --channel-length has no Python keyword
        assert field in params, f"hs.{name} has no keyword {field}"
        assert params[field].default == value, f"hs.{name}({field}=…): {params[field].default!r}, struct {value!r}"


def stub_defaults():
    """`{function: {keyword: default}}` of the literal defaults in the stubs."""
    tree = ast.parse((ROOT / "python" / "heliswim" / "__init__.pyi").read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            a = node.args
            pos = a.args[len(a.args) - len(a.defaults):]
            pairs = list(zip(pos, a.defaults)) + [(k, d) for k, d in zip(a.kwonlyargs, a.kw_defaults) if d is not None]
            out[node.name] = {arg.arg: ast.literal_eval(d) for arg, d in pairs if not (isinstance(d, ast.Constant) and d.value is Ellipsis)}
    return out


def test_stub_defaults_are_the_structs():
    stubs = stub_defaults()
    checked = 0
    for command, fields in DEFAULTS.items():
        name = PYTHON_NAME.get(command, command)
        if name is None:
            continue
        assert name in stubs, f"no stub for hs.{name}"
        for field, value in fields.items():
            if field in stubs[name]:
                assert stubs[name][field] == value, f"stub hs.{name}({field}={stubs[name][field]!r}), struct {value!r}"
                checked += 1
    assert checked >= 30, checked


def test_a_python_call_uses_the_defaults():
    # The trajectory's sample count follows the struct's periods × samples.
    d = DEFAULTS["trajectory"]
    tr = hs.trajectory("e-coli-minicell")
    assert len(tr["t"]) == d["periods"] * d["samples_per_period"] + 1
