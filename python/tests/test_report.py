"""heliswim report --quick through Python (issue #9 §6): the folder has every
section and the figures it links, report.json holds the returned numbers,
and those numbers check against independent computations and the paper.
(The one end-to-end run of the report in the test suite: ~35 s.)"""

import json

import numpy as np
import pytest

import heliswim as hs

HEADINGS = ("Table III", "Table IV", "Table VI", "Fig. 3", "Fig. 4", "Fig. 5", "Fig. 6", "Fig. 7", "Fig. 8", "Fig. 9", "Fig. 10")


def test_quick_report_writes_the_folder_with_checked_numbers(tmp_path):
    out = tmp_path / "r"
    d = hs.report(out, quick=True)
    j = json.loads((out / "report.json").read_text())
    assert d["flow"]["compression"] == pytest.approx(j["flow"]["compression"], rel=1e-15)
    html = (out / "index.html").read_text()
    for h in HEADINGS:
        assert f">{h}</h2>" in html, h
    # Every linked image exists and is a PNG: Figs. 3, 4, 5(a, b), 6(a, b), 7
    # and the two study plots (Figs. 8–10).
    imgs = [part.split('"', 1)[0] for part in html.split('<img src="')[1:]]
    assert len(imgs) == 9
    for name in imgs:
        assert (out / name).read_bytes()[1:4] == b"PNG", name
    assert len(d["table3"]["rows"]) == 3
    # Figs. 5–6: the paper's observation as a number — the velocity gradient
    # behind the body grows when the tail rotates (measured ×1.80 sphere,
    # ×1.31 streamlined).
    c = d["flow"]["compression"]
    assert c[0] > 1.2 and c[1] > 1.1
    # The dragged swimmer carries a force, the swimming one none.
    for case in d["flow"]["cases"]:
        f = np.linalg.norm(case["net_force"])
        assert (f < 1e-6) if case["tail_rotating"] else (f > 1.0), case
    # Fig. 7: classic RFT's isolated-body drag misses the BEM's lateral body
    # force (it has no fitted parameter: a prediction; measured error 5.5).
    # That eq. (19) predicts it is tested out of sample in tests/hi_prediction.rs.
    hi = d["base_case"]["hi"]
    assert hi["lateral_force_error_classic"] > 1.0
    # The pictures' instant has V_y = 0: an independent solve through hs.flow
    # (channel, as the series). Linear interpolation between 64 samples of a
    # sinusoid: ≤ (2π/64)²/8 ≈ 1.2e-3 of the amplitude.
    at = hs.flow("base-case", np.array([[0.0, 5.0, 0.0]]), phase=d["base_case"]["phase_of_zero_vy"])
    assert abs(at["body_velocity"][1]) < 2e-3 * d["base_case"]["lateral_amplitude"]
    # Table IV: the minicell's boundary integral within 3 % of the paper's CFD.
    t4 = d["table4"][0]
    v, w = t4["paper"]
    assert abs(t4["bem_velocity"] - v) < 0.03 * v and abs(t4["bem_rotation"] - w) < 0.03 * w


def test_report_into_a_file_is_an_error(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(hs.OutputError) as e:
        hs.report(f / "sub", quick=True)
    # The message names the folder it could not make and why.
    assert str(f / "sub") in str(e.value) and "Not a directory" in str(e.value)
