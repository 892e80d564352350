"""Every dataset fowtfd writes says what it holds: non-empty ``units`` and ``description``."""

from types import SimpleNamespace

import h5py
import numpy as np
import pytest

from fowtfd.errors import InputError
from fowtfd.io import dataset


def _undocumented(path) -> list[str]:
    """The datasets of ``path`` without a non-empty ``units`` or ``description`` attribute."""
    bad = []

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            for key in ("units", "description"):
                value = obj.attrs.get(key)
                if not isinstance(value, str) or not value.strip():
                    bad.append(f"{name}: {key} = {value!r}")

    with h5py.File(path) as h:
        h.visititems(visit)
    return bad


def _linear_model(wind=12.0):
    from fowtfd.linearize.model import LinearModel
    n, m, p = 3, 2, 2
    return LinearModel(A=-np.eye(n), B=np.ones((n, m)), C=np.ones((p, n)), D=np.zeros((p, m)),
                       state_names=("a", "b", "c"), input_names=("blade_pitch", "wind_speed"),
                       output_names=("rotor_speed", "surge"), x_op=np.zeros(n), u_op=np.zeros(m),
                       y_op=np.zeros(p), wind_speed_m_s=wind, delay_s=0.0, operating_point={},
                       noise_input=np.ones((n, 7)))


def test_dataset_helper_refuses_empty_units(tmp_path):
    with h5py.File(tmp_path / "x.h5", "w") as h:
        with pytest.raises(InputError, match="units"):
            dataset(h, "x", [1.0], units="", description="something")
        with pytest.raises(InputError, match="description"):
            dataset(h, "y", [1.0], units="m", description=" ")
        ds = dataset(h, "z", np.arange(3), units="1", description="a count")
        assert ds.dtype == np.arange(3).dtype and ds.attrs["units"] == "1"


def test_linear_model_and_sweep_files_document_every_dataset(tmp_path):
    from fowtfd.linearize.sweep import SweepResult
    lin = _linear_model()
    assert _undocumented(lin.to_hdf5(tmp_path / "lin.h5")) == []
    sw = SweepResult(wind_speeds=np.array([12.0, 14.0]), models=[lin, _linear_model(14.0)],
                     mode_names=["surge"], frequency_hz=np.ones((2, 1)),
                     damping_ratio=np.ones((2, 1)))
    assert _undocumented(sw.to_hdf5(tmp_path / "sweep.h5")) == []


def test_study_writers_document_every_dataset(tmp_path):
    from fowtfd.studies import isolation, paper
    t = np.arange(5) * 0.1
    outputs = {k: np.ones(5) for k in ("rotor_speed", "surge", "pitch", "blade_pitch",
                                       "generator_torque", "fairlead_tension_1")}
    run = SimpleNamespace(time=t, outputs=outputs)
    o = {"y_hat": np.ones((5, 2)), "z": np.ones((5, 2)), "d": np.ones(5),
         "alarm": np.zeros(5, int), "status": np.zeros(5, int)}
    runs = {"healthy": (run, np.ones((5, 2)), np.ones((5, 2)), o, None)}
    paper._write_results(tmp_path / "paper.h5", runs, 3.0, {}, 0.1, _linear_model(),
                         np.ones((5, 2)))
    assert _undocumented(tmp_path / "paper.h5") == []
    isolation._write(tmp_path, [{"candidates": [], "line": 1, "theta_m": 50.0}], {}, {})
    assert _undocumented(tmp_path / "results.h5") == []


def test_simulation_file_documents_every_dataset(tmp_path, config):
    from fowtfd.models.simulate import simulate
    res = simulate(config, wind=16.0, duration_s=20.0, hs=1.0, tp=8.0, seed=1)
    assert _undocumented(res.to_hdf5(tmp_path / "sim.h5")) == []


def test_report_writers_document_every_dataset(tmp_path, config):
    from fowtfd.studies.mooring_report import run_mooring_report
    from fowtfd.studies.rotor_report import run_rotor_report
    s = run_mooring_report(config, tmp_path, n_points=5, surge_range_m=10.0, plot=False,
                           log=lambda m: None)
    assert _undocumented(s["hdf5"]) == []
    s = run_rotor_report(config, tmp_path, step_m_s=2.0, plot=False, log=lambda m: None)
    assert _undocumented(s["hdf5"]) == []


def test_model_file_writers_document_every_dataset(tmp_path, config):
    from fowtfd.identify import identification_for
    from fowtfd.models.hydro.database import load_database
    from fowtfd.models.rotor.tables import compute_tables, save_tables
    from fowtfd.models.rotor import dtu10mw_blade
    db = load_database()
    assert _undocumented(db.to_hdf5(tmp_path / "hydro.h5")) == []
    tables = compute_tables(dtu10mw_blade(config.rotor), [6.0, 8.0], [0.0, 0.05])
    assert _undocumented(save_tables(tmp_path / "tables.h5", tables)) == []
    assert _undocumented(identification_for(db).to_hdf5(tmp_path / "ident.h5")) == []


def test_campaign_series_file_documents_every_dataset(tmp_path, config):
    from fowtfd.models.simulate import simulate
    from fowtfd.studies.campaign.task import _save_series
    res = simulate(config, wind=16.0, duration_s=5.0, hs=1.0, tp=8.0, seed=1)
    n = len(res.time)
    task = SimpleNamespace(values=lambda: {"wind_m_s": 16.0}, task_id="t0")
    series = {"d": np.ones(n), "alarm": np.zeros(n, int), "z": np.ones((n, 2)),
              "g": np.ones(n), "d2": np.ones(n)}
    _save_series(tmp_path / "series.h5", res, np.ones((n, 5)), np.ones((n, 2)), series, task,
                 ("slow_drift_surge",))
    assert _undocumented(tmp_path / "series.h5") == []
