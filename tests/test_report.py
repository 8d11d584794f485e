"""Figures and tables say what they show (issue 13 items 2, 4, 5)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import slabtrack
from slabtrack.config import describe
from slabtrack.config.checks import PhysicsWarning
from slabtrack.results.figure import missed_passes
from slabtrack.validation.figure import plot_validation

from .conftest import expect_physics_warnings, run_cli, small_config


def _suptitle(fig) -> str:
    return fig._suptitle.get_text() if fig._suptitle is not None else ""


def _hh_short():
    """The Hussein & Hunt moving 1 kN load on a 60 m track, a quick run."""
    return slabtrack.load_config(preset="hussein-hunt-2006").with_updates({
        "track.length": 60.0, "vehicle.start_position": 10.0, "vehicle.end_position": 50.0,
        "solver.time_step": 2e-4, "vehicle.speed": 50.0,
    })  # fmt: skip


def test_run_figure_title_names_the_case():
    """Speed in km/h, axle load in t, slab thickness, k2 in MN/m², irregularity, source."""
    cfg = small_config(**{"vehicle.speed": "120 km/h", "vehicle.axle_load": "14.5 t",
                          "slab.thickness": 0.25, "bearings.stiffness": 25e6,
                          "irregularity.type": "harmonic", "irregularity.amplitude": 5e-4,
                          "irregularity.wavelength": 2.0})  # fmt: skip
    with warnings.catch_warnings():  # the 0.5 m mesh under an irregularity
        warnings.simplefilter("ignore", PhysicsWarning)
        res = slabtrack.simulate(cfg)
        title = _suptitle(res.plot(source="file my.toml"))
    for text in ("file my.toml", "120 km/h", "14.5 t", "d = 0.25 m", "k2 = 25 MN/m²",
                 "harmonic 0.5 mm", "floating slab"):  # fmt: skip
        assert text in title, (text, title)
    # 80 and 120 km/h figures can be told apart
    assert "80 km/h" in describe.case_line(slabtrack.load_config())


def test_case_line_of_a_direct_fixation_track_names_no_slab():
    cfg = slabtrack.load_config(overrides={"track.type": "direct_fixation",
                                           "slab.segment_length": 5.0})  # fmt: skip
    line = describe.case_line(cfg)
    assert "direct fixation" in line and "no slab" in line
    assert "panels" not in line and "k2" not in line and "d = " not in line
    seg = describe.case_line(cfg.with_updates({"track.type": "floating_slab"}))
    assert "5 m panels" in seg


def test_config_source_finds_the_preset_and_counts_changes():
    assert describe.config_source(slabtrack.load_config()) == "preset paper"
    hh = slabtrack.load_config(preset="hussein-hunt-2006")
    assert describe.config_source(hh) == "preset hussein-hunt-2006"
    changed = slabtrack.load_config(overrides={"vehicle.speed": 30.0})
    assert describe.config_source(changed) == "preset paper, 1 value changed"


def test_run_figure_plots_every_sensor_and_warns_of_a_cut_pass():
    """output.sensors = [20, 30] on the base case: the leading bogie starts past 20 m
    and the trailing bogie stops short of 30 m, which the figure and a warning say."""
    cfg = slabtrack.load_config(overrides={"output.sensors": [20.0, 30.0]})
    res = slabtrack.simulate(cfg)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        fig = res.plot()
    messages = [str(w.message) for w in rec if w.category is PhysicsWarning]
    assert len(messages) == 2
    assert messages[0].startswith("sensor x = 20 m: wheelsets 1, 2 start beyond it")
    assert messages[1].startswith("sensor x = 30 m: wheelsets 3, 4 end before it")
    rail = fig.axes[0]
    labels = [line.get_label() for line in rail.lines if not line.get_label().startswith("_")]
    assert labels == ["sensor x = 20 m", "sensor x = 30 m"]
    for n, x in enumerate((20.0, 30.0)):  # each curve is its sensor's history
        curve = [line for line in rail.lines if line.get_label() == f"sensor x = {x:g} m"][0]
        np.testing.assert_allclose(curve.get_ydata(), res.dataset.rail_deflection[:, n] * 1e3)
    assert "20 m: wheelsets 1, 2" in fig._supxlabel.get_text()


def test_run_figure_without_cut_passes_does_not_warn():
    res = slabtrack.simulate(slabtrack.load_config())  # the base case: every axle passes
    with warnings.catch_warnings():
        warnings.simplefilter("error", PhysicsWarning)
        fig = res.plot()
    assert fig._supxlabel is None
    assert missed_passes(res.dataset, res.config) == []


def test_moving_load_foundation_panel_shows_the_dynamic_part():
    """A constant 1 kN load: the panel shows force minus 1 kN, labelled so, on an axis
    of at least +-1 % of it (no offset label turning round-off into oscillation)."""
    with expect_physics_warnings("kink under each wheel"):  # moments are not checked here
        res = slabtrack.simulate(_hh_short())
    fig = res.plot()
    ax = fig.axes[4]
    assert "static 1 kN" in ax.get_ylabel()
    low, high = ax.get_ylim()
    assert high >= 0.01 and low <= -0.01
    data = ax.lines[0].get_ydata()
    assert np.abs(data).max() < 1e-6  # the dynamic part, not 1 kN
    fig.canvas.draw()
    assert ax.yaxis.get_offset_text().get_text() == ""
    assert "moving load 1 kN" in _suptitle(fig) and "180 km/h" in _suptitle(fig)


# ---- validation: computed, written and printed in separate rooms ---------------------
@pytest.fixture(scope="module")
def small_validation(tmp_path_factory):
    """One speed on a coarse mesh, in this process; computed in an empty folder."""
    import os

    from slabtrack import validation

    folder = tmp_path_factory.mktemp("empty")
    before = os.getcwd()
    os.chdir(folder)
    try:
        result = validation.compute_validation([0.0], element_length=0.5, workers=1)
    finally:
        os.chdir(before)
    assert list(folder.iterdir()) == []  # computing writes nothing
    return result


def test_compute_validation_returns_rows_checks_and_verdict(small_validation, capsys):
    v = small_validation
    assert capsys.readouterr().out == ""  # and prints nothing
    assert [r["speed_m_s"] for r in v.table] == [0.0]
    assert set(v.checks) == {"standing_vehicle", "superposition_80kmh", "harmonic_10Hz"}
    assert v.ok and v.summary()["within_tolerance"] is True


def test_validation_lines_carry_units_and_the_writer_writes_the_files(small_validation, tmp_path):
    from slabtrack import validation

    lines = validation.validation_lines(small_validation)
    header = lines[1]
    assert "v [m/s]" in header and "L [m]" in header
    assert "mm per kN" in lines[0]
    assert any("kN m" in line for line in lines)  # moments in engineering units
    paths = validation.write_validation(small_validation, tmp_path)
    assert sorted(paths) == ["figure4.png", "validation.csv", "validation.json",
                            "validation_moments.csv"]
    assert all(p.stat().st_size > 0 for p in paths.values())


def test_validate_cli_prints_units_and_writes(small_validation, tmp_path, capsys, monkeypatch):
    from slabtrack import validation

    calls = []

    def fake(speeds, element_length, workers):
        calls.append((speeds, element_length, workers))
        return small_validation

    monkeypatch.setattr(validation, "compute_validation", fake)
    out_dir = tmp_path / "v"
    code, out, err = run_cli(["validate", "--speeds", "0", "--element-length", "0.5", "-w", "1",
                              "--out", str(out_dir)], capsys, monkeypatch)  # fmt: skip
    assert code == 0, err
    assert calls == [([0.0], 0.5, 1)]
    assert "v [m/s]" in out and "L [m]" in out  # not eaten as markup
    assert (out_dir / "validation.csv").exists() and (out_dir / "figure4.png").exists()
    assert "within tolerance" in out


def test_run_validation_keeps_its_signature_for_scripts(small_validation, tmp_path, monkeypatch):
    from slabtrack import validation
    from slabtrack.validation import output

    # where run_validation looks it up (patched on the package only, the validation ran
    # again and its wall time, in the last line, could differ by a second)
    monkeypatch.setattr(output, "compute_validation", lambda *a: small_validation)
    echoed = []
    assert validation.run_validation(tmp_path, [0.0], 0.5, 1, echoed.append) is True
    assert echoed[:-1] == validation.validation_lines(small_validation)
    assert (tmp_path / "validation.json").exists()


def test_figure4_title_names_track_and_mesh(small_validation):
    from slabtrack.analytic.beams import double_beam

    beam = double_beam(slabtrack.load_config(preset="hussein-hunt-2006"))
    fig = plot_validation(small_validation.table, beam)
    title = fig.axes[0].get_title()
    assert "Hussein & Hunt" in title and "k2 = 50 MN/m²" in title and "elements 0.5 m" in title


# ---- study report: units in every table, a figure for any study ----------------------
def _fake_study_table():
    """A computed-looking table of a study that does not vary the axle load."""
    import pandas as pd

    from slabtrack import studies

    spec = {"name": "speeds", "preset": "paper",
            "grid": {"vehicle.speed": ["60 km/h", "120 km/h"], "bearings.stiffness": [25e6, 50e6]}}  # noqa: E501
    study = studies.build_study(spec)
    rows = []
    for c in study.cases:
        v, k = c.params["vehicle.speed"], c.params["bearings.stiffness"]
        row = {"case": c.index, **c.params, "seed": None}
        for m in study.metrics:
            row[m] = (1 + v / 100) * (50e6 / k) * (2.9e-3 if "deflection" in m else 4.3e5)
        row.update(wall_time=1.5, status="ok", error="", digest=c.digest)
        rows.append(row)
    return study, pd.DataFrame(rows)


def test_report_table_is_in_engineering_units_with_units_in_the_headers(tmp_path):
    from slabtrack.studies import report

    study, table = _fake_study_table()
    text = report._markdown_table(table, study)
    head = text.splitlines()[0]
    for col in ("vehicle.speed [km/h]", "bearings.stiffness [MN/m²]",
                "max rail deflection [mm]", "max rail moment [kN m]", "max contact force [kN]",
                "slab frequency [Hz]", "insertion loss 20-100 Hz [dB]",
                "wall time [s]"):  # fmt: skip
        assert col in head, (col, head)
    first = text.splitlines()[2].split(" | ")
    assert first[1] == "60" and first[2] == "25"  # km/h, MN/m²: not 16.6667, 2.5e+07
    assert first[3] == f"{(1 + 60 / 3.6 / 100) * 2 * 2.9:.4g}"  # mm, not 0.0058...


def test_a_study_not_varying_the_axle_load_gets_figures_and_says_so(tmp_path):
    from slabtrack.studies import figures as study_figures
    from slabtrack.studies import report

    study, table = _fake_study_table()
    paths = report.write_report(study, table, tmp_path)
    figures = sorted(n for n in paths if n.endswith(".png"))
    assert "fig_rail_deflection.png" in figures and "fig_slab_frequency.png" in figures
    assert not any(n.endswith("Hz.png") for n in figures)  # bands stay in the table
    text = (tmp_path / "report.md").read_text()
    assert "Figures written: fig_rail_deflection.png" in text
    for name in figures:
        assert (tmp_path / name).stat().st_size > 0 and f"]({name})" in text
    fig = study_figures.plot_any_study(table[table.status == "ok"], study, "max_rail_deflection")
    assert [ax.get_xlabel() for ax in fig.axes] == ["vehicle.speed [km/h]",
                                                    "bearings.stiffness [MN/m²]"]  # fmt: skip
    assert fig.axes[0].get_ylabel() == "max rail deflection [mm]"
    title = _suptitle(fig)
    assert "study speeds, varied: vehicle.speed, bearings.stiffness" in title
    assert "preset paper" in title
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["bearings.stiffness = 25 MN/m²", "bearings.stiffness = 50 MN/m²"]


def test_results_dataset_names_allow_attribute_access_and_carry_units():
    from slabtrack import studies

    study, table = _fake_study_table()
    ds = studies.to_dataset(study, table)
    assert ds.vehicle_speed.attrs["config_key"] == "vehicle.speed"
    assert ds.vehicle_speed.attrs["units"] == "m/s"  # SI kept in the file
    assert ds.bearings_stiffness.attrs["units"] == "N/m per m of track"
    assert ds.max_rail_deflection.attrs["units"] == "m"
    assert float(ds.vehicle_speed.max()) == pytest.approx(120 / 3.6)


@pytest.mark.parametrize(("low", "high", "scale"), [
    (0.9, 290.0, {}), (4e-9, 6e-8, {}), (2e-3, 12.0, {}), (3.0, 7.0, {}),
    (0.3, 700.0, {"base": 2}), (2e-3, 12.0, {"subs": [2, 5]}),
])  # fmt: skip
def test_plain_log_labels_are_matplotlibs_own_in_plain_text(low, high, scale):
    """The plain labels of a log axis (superscript digits, no mathematical text) stand at
    matplotlib's ticks and say what its own labels say, its mathematical text rewritten,
    tick for tick, major and minor: over 2.5 decades, over 1.2 (minor ticks labelled too),
    within one, in base 2, with minor ticks at given places (left unlabelled)."""
    from slabtrack.io.figures import _pyplot, plain_log_labels

    plt = _pyplot()
    labels = {}
    for plain in (False, True):
        fig, ax = plt.subplots()
        ax.plot([low, high], [low, high])
        ax.set_yscale("log", **scale)
        if plain:
            plain_log_labels(ax)
        fig.canvas.draw()
        labels[plain] = [(t.get_position(), t.get_text()) for t in
                         ax.get_yticklabels() + ax.get_yticklabels(minor=True)]  # fmt: skip
        plt.close(fig)
    assert [p for p, _ in labels[True]] == [p for p, _ in labels[False]]
    assert [t.replace("$\\mathdefault{", "").replace("}$", "").replace("\\times", "×")
            for _, t in labels[False]] == [_unsuperscript(t) for _, t in labels[True]]  # fmt: skip
    assert any(t for _, t in labels[True]) and not any("$" in t for _, t in labels[True])


def _unsuperscript(label: str) -> str:
    """``2×10⁻⁸`` -> ``2×10^{-8}``: the plain label back in the exponent notation of
    matplotlib's mathematical text, to compare the two (written out independently)."""
    import re

    digits = dict(zip("⁻⁰¹²³⁴⁵⁶⁷⁸⁹", "-0123456789", strict=True))
    return re.sub("[⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+", lambda m: "^{" + "".join(digits[c] for c in m.group())
                  + "}", label)  # fmt: skip


def test_plain_log_labels_rewrite_every_form_and_leave_other_formatters_alone():
    """Literal cases of the rewrite; a formatter that is not the log scale's own is kept; the
    isolation figures carry no mathematical text."""
    from matplotlib.ticker import NullFormatter

    from slabtrack.io.figures import _plain, _pyplot, plain_log_labels

    assert _plain(r"$\mathdefault{2\times10^{-8}}$") == "2×10⁻⁸"
    assert _plain(r"$\mathdefault{2.5\times10^{3}}$") == "2.5×10³"
    assert _plain(r"$\mathdefault{1.5\times2^{3}}$") == "1.5×2³"
    assert _plain(r"$\mathdefault{10^{0}}$") == "10⁰"
    assert _plain(r"$\mathdefault{10^{12}}$") == "10¹²"
    assert _plain("") == "" and _plain("25") == "25"
    plt = _pyplot()
    fig, ax = plt.subplots()
    ax.loglog([1.0, 100.0], [1.0, 100.0])
    ax.yaxis.set_minor_formatter(NullFormatter())
    plain_log_labels(ax)
    plain_log_labels(ax)  # twice: wrapped once
    assert isinstance(ax.yaxis.get_minor_formatter(), NullFormatter)
    assert type(ax.yaxis.get_major_formatter().inner).__name__ == "LogFormatterSciNotation"
    plt.close(fig)
