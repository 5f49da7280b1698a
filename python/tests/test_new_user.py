"""Issue #48, item 5: bad arguments raise ConfigError in Python's own words,
naming the argument (before: OverflowError, a str phase accepted, CLI flag
names, a sweep error pointing at a file the user never wrote)."""

import pytest

import heliswim as hs


def test_negative_counts_are_config_errors_naming_the_argument():
    # Was: OverflowError: can't convert negative int to unsigned.
    with pytest.raises(hs.ConfigError, match="`periods`"):
        hs.trajectory("e-coli-minicell", periods=-1)
    with pytest.raises(hs.ConfigError, match="`phases`.*whole number"):
        hs.rft("e-coli-minicell", phases=2.5)
    with pytest.raises(hs.ConfigError, match="`rtol`.*a number"):
        hs.trajectory("e-coli-minicell", rtol="1e-6")
    with pytest.raises(hs.ConfigError, match="rft\\(\\).*unexpected keyword"):
        hs.rft("e-coli-minicell", phase=3)


def test_messages_name_keyword_arguments_not_cli_flags():
    # Was: invalid input `--phases`.
    with pytest.raises(hs.ConfigError) as e:
        hs.rft("e-coli-minicell", phases=1)
    assert "`phases`" in str(e.value) and "--phases" not in str(e.value).split(":")[0]


def test_a_string_phase_is_refused():
    # Was: Model.velocity("0.3") accepted (numpy read it as 0.3).
    m = hs.Model("e-coli-minicell")
    for bad in ["0.3", ["0.1", "0.2"], True]:
        with pytest.raises(hs.ConfigError, match="`phase`.*expected a float"):
            m.velocity(bad)
    assert m.velocity(0.3).shape == (6,)


def test_a_sweep_with_an_unknown_key_names_the_axis():
    # Was: "config file sweep case: line 28, ..." (a file the user never wrote).
    with pytest.raises(hs.ConfigError) as e:
        hs.sweep("base-case", {"tail.amplitde": [0.1, 0.2]})
    msg = str(e.value)
    assert "tail.amplitde" in msg and "sweep case: line" not in msg, msg


def test_a_unit_slip_warns():
    # Item 7: a 0.82 m body with a 6 µm tail ran without a word.
    cfg = hs.preset("e-coli-minicell")
    cfg["body"]["length"] = cfg["body"]["diameter"] = 0.82
    with pytest.warns(UserWarning, match="same unit"):
        hs.rft(cfg)


def test_python_level_functions_check_their_arguments_too():
    # flow, optimize_body and wall_table are Python functions over the
    # native ones: the same checks (was: OverflowError from the native call).
    with pytest.raises(hs.ConfigError, match="`resolution`"):
        hs.flow("base-case", plane="xz", resolution=-1)
    with pytest.raises(hs.ConfigError, match="`modes`.*whole number"):
        hs.optimize_body(modes=2.5)
