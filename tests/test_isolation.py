"""Vibration isolation: reference track, textbook wheelset, moving-roughness IL, pass-by.

References: the moving-roughness model (Thompson, *Railway Noise and Vibration*, 2009,
ch. 11; Sheng, Jones & Thompson, J. Sound Vib. 267 (2003) 621-635); the two-mass
picture of a floating slab (rail mass on pads on slab mass on bearings), whose force
transmissibility crosses 1 at sqrt(2) f0 whatever its damping.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import xarray as xr

import slabtrack
from slabtrack import analytic
from slabtrack.config.base import ConfigError
from slabtrack.config.isolation_checks import IsolationWarning
from slabtrack.config.vehicle import G
from slabtrack.isolation.analysis import isolation
from slabtrack.isolation.case import reference_config
from slabtrack.isolation.two_mass import slab_frequency
from slabtrack.spectra.bands import band_power, third_octave_bands
from slabtrack.spectra.levels import level_db
from slabtrack.validation import double_beam

from .conftest import expect_physics_warnings, run_cli, small_config


def _quiet_isolation(cfg, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IsolationWarning)
        return isolation(cfg, **kwargs)


# ---------------------------------------------------------------------------------------
# the reference track and the textbook vehicle in the time domain
# ---------------------------------------------------------------------------------------
def test_direct_fixation_run_has_no_slab_and_carries_the_weight():
    """Direct fixation: rail on pads on a rigid invert.  Static check: the pads carry the
    whole train weight (4 axle loads) to the invert, to 1e-9 relative at t = 0."""
    cfg = small_config(**{"track.type": "direct_fixation"})
    ds = slabtrack.simulate(cfg).dataset
    assert not [name for name in ds.data_vars if name.startswith("slab_")]
    weight = 4 * cfg.vehicle.axle_load * G
    assert ds.foundation_force.values[0] == pytest.approx(weight, rel=1e-9)


def test_wheelset_vehicle_presses_with_its_axle_load():
    """vehicle.model = wheelset: one mass Mw under the constant force axle_load * g; at
    the static start the contact force equals that force to 1e-9 (Newton converged)."""
    cfg = small_config(**{"vehicle.model": "wheelset", "vehicle.axle_load": "12 t"})
    with expect_physics_warnings("no axle passes the sensor at x = 20 m"):  # a 0.05 s run
        ds = slabtrack.simulate(cfg).dataset
    assert ds.contact_force.shape[1] == 1
    assert list(ds.vehicle_dof.values) == ["wheelset_bounce"]
    assert ds.contact_force.values[0, 0] == pytest.approx(12000 * G, rel=1e-9)


def test_wheelset_train_needs_a_spacing():
    with pytest.raises(ConfigError, match="vehicle.spacing"):
        slabtrack.load_config(overrides={"vehicle.model": "wheelset", "vehicle.count": 2})


# ---------------------------------------------------------------------------------------
# frequency domain: the textbook single wheelset, checked independently
# ---------------------------------------------------------------------------------------
def _hertz_stiffness(radius: float, axle_force: float) -> float:
    """k_H = n 1.5 C_H^(2/3) (P/n)^(1/3), n = 2 wheels, C_H = G^-1.5, G = 4.57e-8 R^-0.149
    (new conical tread), written out here independently of slabtrack.contact."""
    c_h = (4.57e-8 * radius**-0.149) ** -1.5
    return 2 * 1.5 * c_h ** (2 / 3) * (axle_force / 2) ** (1 / 3)


def test_single_wheelset_band_il_equals_the_textbook_model():
    """One free wheelset on the roughness: F = -r / (1/k_H - 1/(Mw w^2) + alpha),
    F_inv = T F, with alpha the infinite-track rail receptance (wavenumber integral for
    the double beam, closed form 1/(8 EI beta^3) for direct fixation) and T the two-mass
    transmissibility, also infinite-track.  The FE track is 400 m long with 0.5 m
    elements (its receptance is within 0.12 % of the infinite one, test_frequency), so
    band levels and IL agree to 0.05 dB in every band from 2 to 250 Hz."""
    cfg = slabtrack.load_config(overrides={
        "track.length": 400, "vehicle.model": "wheelset", "vehicle.axle_load": "10 t",
        "vehicle.wheelset_mass": 1500, "vehicle.speed": "60 km/h", "bearings.stiffness": 30e6,
        "isolation.band_min": 2, "isolation.frequency_step": 0.5, "isolation.passby": False,
    })  # fmt: skip
    ds = _quiet_isolation(cfg).dataset
    f = ds.frequency.values
    omega = 2 * np.pi * f
    k_h = _hertz_stiffness(0.46, 10000 * G)
    beam = double_beam(cfg)
    alpha = {
        "slab": analytic.double_beam_receptance(beam, f).rail,
        "reference": analytic.winkler_beam_receptance(
            cfg.rail.bending_stiffness, cfg.rail.mass, cfg.pads.stiffness, cfg.pads.damping, f
        ),
    }
    z1 = cfg.pads.stiffness + 1j * omega * cfg.pads.damping
    z2 = cfg.bearings.stiffness + 1j * omega * cfg.bearings.damping
    m1, m2 = cfg.rail.mass, cfg.slab.mass
    transmissibility = {
        "slab": z1 * z2 / ((z1 - m1 * omega**2) * (z1 + z2 - m2 * omega**2) - z1**2),
        "reference": z1 / (z1 - m1 * omega**2),
    }
    bands = third_octave_bands(2, 250)
    level = {}
    for track in ("slab", "reference"):
        force = -1.0 / (1 / k_h - 1 / (1500 * omega**2) + alpha[track])
        spectrum = np.abs(transmissibility[track] * force) ** 2 * ds.roughness_psd.values
        level[track] = level_db(band_power(f, spectrum, bands))
        np.testing.assert_allclose(ds.force_level.sel(track=track), level[track], atol=0.05)
    np.testing.assert_allclose(ds.insertion_loss, level["reference"] - level["slab"], atol=0.05)


# ---------------------------------------------------------------------------------------
# frequency domain: the two-mass picture
# ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def base_case_isolation():
    cfg = slabtrack.load_config(overrides={"isolation.passby": False})
    return cfg, _quiet_isolation(cfg)


def test_base_case_il_is_negative_around_f0_and_positive_above_the_onset(base_case_isolation):
    """The paper's base case against direct fixation.  Two-mass system: the invert force
    per unit rail force exceeds the reference's between f0 and sqrt(2) f0 and falls below
    it above (blocked force: exact, every frequency).  With the wheel on the roughness, the
    band IL is negative in the bands around f0 and positive in every band above the onset
    except where the wheel-track resonance on the softer slab track raises the contact
    force more than the bearings isolate (the 40 Hz band here, -0.8 dB: the summed contact
    force 9.6 dB above the reference's) -- and the report says so."""
    cfg, result = base_case_isolation
    ds = result.dataset
    f0 = slab_frequency(cfg)
    assert ds.attrs["slab_frequency"] == pytest.approx(f0)
    assert ds.attrs["isolation_onset"] == pytest.approx(math.sqrt(2) * f0)
    f = ds.frequency.values
    blocked = 20 * np.log10(ds.transmissibility.sel(track="reference")
                            / ds.transmissibility.sel(track="slab")).values  # fmt: skip
    assert np.all(blocked[(f > f0) & (f < 0.99 * math.sqrt(2) * f0)] < 0)
    assert np.all(blocked[f > 1.01 * math.sqrt(2) * f0] > 0)
    bands, il = ds.band.values, ds.insertion_loss.values
    around_f0 = (ds.band_upper.values > f0 / 1.25) & (ds.band_lower.values < f0 * 1.1)
    assert np.all(il[around_f0] < 0)
    above = ds.band_lower.values > math.sqrt(2) * f0
    contact_rise = (ds.contact_force_level.sel(track="slab")
                    - ds.contact_force_level.sel(track="reference")).values  # fmt: skip
    exceptions = above & (il <= 0)
    assert np.all(contact_rise[exceptions] > 0)  # explained by the contact force
    assert list(bands[exceptions]) == [40.0]
    assert any("40 Hz, above the onset" in note for note in result.notes)
    assert np.all(il[above & (bands >= 50)] > 10)


def test_zero_crossing_rises_with_bearing_stiffness_as_the_two_mass_system_predicts():
    """k2 = 25 .. 110 MN/m^2.  Two-mass system: the transmissibilities cross at sqrt(2) f0,
    and f0 ~ k2^(1/2) (the rail mass adds 1.7 %, fitted exponent 0.49998): the blocked-force
    crossing exponent must be 0.50 +- 0.01 (measured 0.4995).  The moving-roughness IL
    crosses 0 dB earlier, where the slab track's receptance peak under the wheel lowers
    the contact force, and rises more slowly with k2 (measured exponent 0.325): it must
    rise monotonically, with an exponent between 0.2 and 0.5, and lie between f0 and
    sqrt(2) f0."""

    def crossing(f, y, start):
        i = np.flatnonzero((f[:-1] > start) & (y[:-1] < 0) & (y[1:] >= 0))[0]
        return f[i] - y[i] * (f[i + 1] - f[i]) / (y[i + 1] - y[i])

    stiffness = np.array([25e6, 50e6, 70e6, 110e6])
    blocked, moving, f0 = [], [], []
    for k2 in stiffness:
        cfg = slabtrack.load_config(overrides={
            "bearings.stiffness": k2, "track.length": 200, "isolation.band_min": 4,
            "isolation.band_max": 63, "isolation.passby": False,
        })  # fmt: skip
        ds = _quiet_isolation(cfg).dataset
        f = ds.frequency.values
        f0.append(slab_frequency(cfg))
        ratio = 20 * np.log10(ds.transmissibility.sel(track="reference")
                              / ds.transmissibility.sel(track="slab")).values  # fmt: skip
        blocked.append(crossing(f, ratio, f0[-1]))
        moving.append(crossing(f, ds.insertion_loss_spectrum.values, f0[-1]))
    slope_blocked = np.polyfit(np.log(stiffness), np.log(blocked), 1)[0]
    slope_moving = np.polyfit(np.log(stiffness), np.log(moving), 1)[0]
    assert slope_blocked == pytest.approx(0.5, abs=0.01)
    np.testing.assert_allclose(np.array(blocked) / np.array(f0), math.sqrt(2), rtol=2e-3)
    assert np.all(np.diff(moving) > 0)
    assert 0.2 < slope_moving < 0.5
    assert np.all((np.array(moving) > f0) & (np.array(moving) < np.array(blocked)))


# ---------------------------------------------------------------------------------------
# time domain against frequency domain
# ---------------------------------------------------------------------------------------
def test_passby_agrees_with_the_frequency_domain_model():
    """The paper's vehicle at 80 km/h on the literature roughness (CNOSSOS-EU average rail
    roughness plus German low-disturbance geometry; the contact stays closed), 200 m
    track: the pass-by's band IL (nonlinear Hertz, moving train, Welch over 7 s) agrees
    with the frequency-domain IL within 2 dB in every band from 8 to 100 Hz (measured:
    1.5 dB at 16 Hz, below 0.6 dB elsewhere).  On a 120 m track the two differ by up to
    3.2 dB (40 Hz): the slab's end reflections make the receptance under a moving train
    depend on its position, which the report quantifies."""
    cfg = slabtrack.load_config(overrides={
        "track.length": 200, "isolation.band_min": 8, "isolation.band_max": 100,
    })  # fmt: skip
    result = _quiet_isolation(cfg, passby=True)
    ds = result.dataset
    il, ilp = ds.insertion_loss.values, ds.insertion_loss_passby.values
    assert np.all(np.isfinite(ilp))
    np.testing.assert_allclose(ilp, il, atol=2.0)
    assert ds.attrs["passby_mesh_passing_frequency"] > ds.band_upper.values[-1]
    assert any("outside the reported bands" in note for note in result.notes)
    assert any("agree within 2 dB in every band" in note for note in result.notes)
    assert ds.attrs["passby_contact_min"] > 0


def test_report_explains_where_the_models_differ():
    """On a 120 m track (4 s of pass-by, 2 Welch segments) the models differ by more than
    2 dB in some band (measured 3.4 dB at 40 Hz); the report names the band and quantifies
    the candidate causes (estimate variance, finite track, nonlinear contact, Doppler).
    Driving the frequency model with the roughness the run actually met must bring it
    closer to the pass-by there (measured 1.8 dB): the realisation is part of the cause."""
    cfg = slabtrack.load_config(overrides={
        "track.length": 120, "isolation.band_min": 8, "isolation.band_max": 100,
    })  # fmt: skip
    result = _quiet_isolation(cfg, passby=True)
    ds = result.dataset
    diff = np.abs(ds.insertion_loss_passby - ds.insertion_loss).values
    worst = ds.band.values[np.argmax(diff)]
    assert diff.max() > 2.0
    text = [n for n in result.notes if n.startswith(f"At {worst:g} Hz the models differ")]
    assert text and all(w in text[0] for w in ("95 % intervals", "finite track", "Doppler"))
    realised = abs(ds.insertion_loss_passby - ds.insertion_loss_realised).sel(band=worst)
    assert realised < diff.max()


# ---------------------------------------------------------------------------------------
# outputs and input errors
# ---------------------------------------------------------------------------------------
def test_isolation_outputs(base_case_isolation, tmp_path):
    """isolation.nc holds the named variables with units; bands.csv one row per band;
    report.md the headline numbers; the smooth rail got the literature roughness."""
    cfg, result = base_case_isolation
    paths = result.write(tmp_path)
    ds = xr.open_dataset(paths["netcdf"])
    for name in ("receptance", "receptance_phase", "transmissibility",
                 "transmissibility_phase", "force_level", "insertion_loss",
                 "insertion_loss_spectrum"):  # fmt: skip
        assert "units" in ds[name].attrs, name
    assert list(ds.track.values) == ["slab", "reference"]
    assert ds.band.values[0] == 1 and ds.band.values[-1] == 250
    assert ds.band.attrs["units"] == "Hz" and ds.frequency.attrs["units"] == "Hz"
    for key in ("slab_frequency", "isolation_onset", "insertion_loss_20_100"):
        assert np.isfinite(ds.attrs[key])
    assert "isolation.roughness" in ds.attrs["roughness"]
    table = result.band_table()
    assert len(table) == 25 and (tmp_path / "bands.csv").read_text().count("\n") == 26
    report = (tmp_path / "report.md").read_text()
    assert f"{ds.attrs['slab_frequency']:.2f} Hz" in report
    assert "negative" in report
    for figure in ("receptance", "transmissibility", "insertion_loss"):
        assert paths[figure].stat().st_size > 10_000


def test_reference_file_supplies_the_track_only(tmp_path):
    """A reference configuration file contributes its track sections; vehicle, contact
    and roughness stay the slab configuration's."""
    path = tmp_path / "stiff.toml"
    path.write_text('[bearings]\nstiffness = "110 MN/m^2"\n[vehicle]\nspeed = "40 km/h"\n')
    cfg = slabtrack.load_config(overrides={"vehicle.speed": "100 km/h"})
    ref = reference_config(cfg, path)
    assert ref.bearings.stiffness == 110e6
    assert ref.vehicle.speed == cfg.vehicle.speed


def test_isolation_cli(tmp_path, capsys, monkeypatch):
    out = tmp_path / "iso"
    code, text, err = run_cli(["isolation", "--no-passby", "--set", "isolation.band_min=20",
                               "--set", "isolation.band_max=100", "--out", str(out), "-q"],
                              capsys, monkeypatch)  # fmt: skip
    assert code == 0, err
    assert "IL [dB]" in text and "band [Hz]" in text
    assert (out / "isolation.nc").exists() and (out / "report.md").exists()
    code, _, err = run_cli(["isolation", "--no-passby", "--out", str(out)], capsys, monkeypatch)
    assert code == 2 and "--force" in err


def test_figures_and_report_say_which_case_they_show(tmp_path, capsys, monkeypatch):
    """Issue 13: the isolation figures' titles and report.md name the configuration, the
    train, the slab track, the reference (a file by its name) and the roughness used."""
    ref = tmp_path / "stiff.toml"
    ref.write_text('[bearings]\nstiffness = "110 MN/m^2"\n')
    out = tmp_path / "iso"
    code, _, err = run_cli(["isolation", "--no-passby", "--reference", str(ref), "--set",
                            "slab.thickness=0.4", "--out", str(out), "-q"], capsys,
                           monkeypatch)  # fmt: skip
    assert code == 0, err
    with xr.open_dataset(out / "isolation.nc") as ds:
        case = ds.attrs["case"]
    source, against, rough = case.splitlines()
    assert source.startswith("preset paper + 1 --set: Manchester vehicle, axle load 11 t at "
                             "80 km/h") and "d = 0.4 m, k2 = 50 MN/m²" in source  # fmt: skip
    # the reference file's track sections replace the slab's: its own (preset) thickness
    assert against.startswith("against file stiff.toml: floating slab d = 0.3 m, k2 = 110")
    assert "isolation.roughness = 'literature'" in rough
    report = (out / "report.md").read_text()
    assert all(f"- {line}" in report for line in case.splitlines())
    from slabtrack.isolation import figures

    titles = []
    import matplotlib.figure

    real = matplotlib.figure.Figure.suptitle
    monkeypatch.setattr(matplotlib.figure.Figure, "suptitle",
                        lambda self, t, **kw: titles.append(t) or real(self, t, **kw))
    labels = []  # the tick labels each figure was saved with
    save = matplotlib.figure.Figure.savefig

    def saved(self, *args, **kwargs):  # noqa: ANN001, ANN002, ANN003, ANN202
        save(self, *args, **kwargs)
        labels.extend(t.get_text() for ax in self.axes
                      for t in ax.get_xticklabels() + ax.get_yticklabels())  # fmt: skip

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", saved)
    with xr.open_dataset(out / "isolation.nc") as ds:
        figures.plot_isolation(ds.load(), tmp_path)
    assert len([t for t in titles if "against file stiff.toml" in t.replace("\n", " ")]) >= 3
    # the log axes in plain text (slabtrack.io.figures.plain_log_labels)
    assert "10¹" in labels and not any("$" in t for t in labels)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--reference", "missing.toml"], "missing.toml"),
        (["--set", "isolation.band_max=240"], "isolation.band_max"),
        (["--set", "isolation.band_min=100", "--set", "isolation.band_max=50"],
         "isolation.band_min"),  # fmt: skip
        (["--set", "isolation.passby_time_step=0.01"], "isolation.passby_time_step"),
        (["--set", "track.element_length=2"], "track.element_length"),
        (["--set", "isolation.frequency_step=-1"], "isolation.frequency_step"),
        (["--set", "irregularity.type='harmonic'"], "irregularity.type"),
        (["--set", "vehicle.model='moving_load'"], "vehicle.model"),
        (["--set", "isolation.roughness='bumpy'"], "isolation.roughness"),
    ],
)
def test_isolation_bad_input_exits_2_naming_the_key(args, needle, tmp_path, capsys,
                                                    monkeypatch):  # fmt: skip
    code, _, err = run_cli(["isolation", "--no-passby", "--out", str(tmp_path / "x"), *args],
                           capsys, monkeypatch)  # fmt: skip
    assert code == 2, err
    assert needle in err
    assert "Traceback" not in err


def test_bad_reference_and_roughness_files_are_named(tmp_path, capsys, monkeypatch):
    bad_ref = tmp_path / "ref.toml"
    bad_ref.write_text("[bearings]\nstiffnes = 3\n")
    code, _, err = run_cli(["isolation", "--no-passby", "--reference", str(bad_ref), "--out",
                            str(tmp_path / "a")], capsys, monkeypatch)  # fmt: skip
    assert code == 2 and "reference" in err and "stiffnes" in err
    rough = tmp_path / "rough.csv"
    rough.write_text("wavelength_cm,level_db\n10,3\n5,1\n")  # 8 and 6.3 cm missing
    code, _, err = run_cli(["isolation", "--no-passby", "--set",
                            "irregularity.roughness='file'", "--set",
                            f"irregularity.roughness_file='{rough}'", "--out",
                            str(tmp_path / "b")], capsys, monkeypatch)  # fmt: skip
    assert code == 2 and "roughness_file" in err and "contiguous" in err


def test_isolation_warns_for_a_coarse_mesh_or_time_step():
    """Runs, but needs care: fewer than 4 elements per free rail bending wavelength at the
    top band's upper edge (2.72 m at 282 Hz: 0.8 m elements), or fewer than 10 pass-by
    steps per period there."""
    from slabtrack.config.isolation_checks import isolation_warnings

    cfg = slabtrack.load_config(overrides={"track.element_length": 0.8, "track.length": 48})
    assert any("coarse for the rail's bending waves" in w for w in isolation_warnings(cfg))
    cfg = slabtrack.load_config(overrides={"isolation.passby_time_step": 1e-3})
    assert any("steps per period" in w for w in isolation_warnings(cfg))
    cfg = slabtrack.load_config(overrides={"track.length": 200})
    assert isolation_warnings(cfg) == []


def test_direct_fixation_matches_hetenyi():
    """A slowly moving 100 kN load on the direct-fixation track is Hetényi's beam on a
    Winkler foundation (Beams on Elastic Foundation, 1946): w0 = P beta / (2 k),
    M0 = P / (4 beta), beta = (k / 4 EI)^(1/4).  0.5 m elements, 1 m/s: within 0.1 %
    (measured 0.04 % and 0.012 %)."""
    cfg = slabtrack.load_config(overrides={
        "track.type": "direct_fixation", "vehicle.model": "moving_load",
        "vehicle.loads": [1e5], "vehicle.speed": 1.0, "vehicle.start_position": 20,
        "solver.duration": 5.0, "solver.time_step": 1e-3,
    })  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = slabtrack.simulate(cfg).metrics()
    ei, k = cfg.rail.bending_stiffness, cfg.pads.stiffness
    beta = (k / (4 * ei)) ** 0.25
    assert m["max_rail_deflection"] == pytest.approx(1e5 * beta / (2 * k), rel=1e-3)
    assert m["max_rail_moment"] == pytest.approx(1e5 / (4 * beta), rel=1e-3)


def test_isolation_can_leave_its_warnings_to_the_caller():
    """warn=False (a study's metrics): none of the configuration's IsolationWarnings is
    emitted; without it they are (a 1 m mesh is coarse for the 250 Hz band)."""
    from slabtrack.config.isolation_checks import isolation_warnings

    cfg = small_config(**{"track.element_length": 1.0, "isolation.passby": False})
    assert any("coarse for the rail's bending waves" in m for m in isolation_warnings(cfg))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        isolation(cfg, passby=False, warn=False)
    assert not [w for w in caught if issubclass(w.category, IsolationWarning)]
    with pytest.warns(IsolationWarning):
        isolation(cfg, passby=False)
