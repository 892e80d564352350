"""The float32 observer cross-compiled for a Cortex-M4F and run under QEMU (issue 20 item 4):
runs when arm-none-eabi-gcc, newlib and qemu-system-arm are installed, skips otherwise."""

import numpy as np
import pytest

from fowtfd.targets.embedded import (FLASH_BYTES, RAM_BYTES, paper_run, replay_check,
                                     toolchain_missing)

pytestmark = pytest.mark.skipif(toolchain_missing() is not None,
                                reason=f"embedded toolchain: {toolchain_missing()}")


def test_cortex_m4_replay_of_a_paper_fault_run(tmp_path):
    """A shortened paper-study fault run (400 s, line 1 parts at the fairlead at 300 s) replayed
    on QEMU's mps2-an386: outputs equal to the host float32 library's to 1e-5 relative, the
    same alarms and status codes, the program within 256 kB flash / 64 kB RAM, a shallow stack."""
    obs, U, Y = paper_run(duration_s=400.0, fault_time_s=300.0, seed=1, settle_s=100.0)
    Y = Y.copy()
    Y[1000, 1] = np.nan                       # a dropped measurement: status 1 on both
    r = replay_check(obs, U, Y, tmp_path)
    assert r["steps"] == len(U)
    assert max(r["max_relative_difference"].values()) <= 1e-5, r["max_relative_difference"]
    assert r["alarms_identical"] and r["status_identical"]
    assert r["alarms"] > 0                    # the fault is seen on the target
    assert r["fits_256k_flash_64k_ram"]
    assert r["flash_bytes"] <= FLASH_BYTES and r["ram_bytes_with_stack"] <= RAM_BYTES
    assert r["sections"][".text"] > 4 * obs.n * obs.n // 2      # the tables are in flash
    assert 0 < r["stack_high_water_bytes"] < 1024
    out = np.fromfile(tmp_path / "outputs.bin", dtype=[("y_hat", "<f4", (3,)),
                                                       ("z", "<f4", (3,)), ("d", "<f4"),
                                                       ("alarm", "<i4"), ("status", "<i4")])
    assert out["status"][1000] == 1 and np.sum(out["status"] != 0) == 1
    assert not out["alarm"][1000:3000].any() and out["alarm"][3000:].any()


@pytest.mark.slow
def test_cortex_m4_replay_of_a_scheduled_turbulent_fault_run(tmp_path):
    """The turbulence study's scheduled observer (a 3-point grid here, to keep it short; the
    CasADi structural model inside, in float) on a class-B run at 16 m/s in which line 1 parts
    at 220 s, replayed on the emulated M4: outputs equal to the host's float32 build of the same
    loops (-DFOWTFD_SCALAR: the M4 has no SIMD) to 1e-5 relative, the same alarms and status
    codes; the sizes reported (it does not fit 256 kB of flash: 61 kB of tables per grid point)."""
    from fowtfd.targets.embedded import RECORD_SCHED, scheduled_run
    sobs, cus, U, Y = scheduled_run(duration_s=300.0, fault_time_s=220.0,
                                    schedule_winds=(14.0, 16.0, 18.0), settle_s=100.0)
    r = replay_check(sobs, U, Y, tmp_path, cusum=cus, wind0=16.0)
    assert r["library"] == "fowtfd_sched" and r["steps"] == len(U)
    assert max(r["max_relative_difference"].values()) <= 1e-5, r["max_relative_difference"]
    assert r["alarms_identical"] and r["status_identical"]
    out = np.fromfile(tmp_path / "outputs.bin", dtype=RECORD_SCHED)
    assert out["alarm"][2200:].any()             # the break is seen on the target
    assert r["ram_bytes_with_stack"] <= RAM_BYTES and 0 < r["stack_high_water_bytes"] < 8192
    assert r["flash_bytes"] > FLASH_BYTES and not r["fits_256k_flash_64k_ram"]


@pytest.mark.slow
def test_cortex_m4_reduced_scheduled_observer_fits_256k(tmp_path):
    """The study's scheduled observer on its whole 18-point grid, reduced to 32 states on one
    basis (``states=32``): within 256 kB of flash and 64 kB of RAM (measured 249,712 B and
    10,616 B), outputs bit-identical to the host's scalar float32 build on a 300 s class-B run
    in which line 1 parts at 220 s, and the break seen on the target."""
    from fowtfd.targets.embedded import RECORD_SCHED, scheduled_run
    sobs, cus, U, Y = scheduled_run(duration_s=300.0, fault_time_s=220.0, settle_s=100.0,
                                    states=32)
    assert sobs.n == 32 and len(sobs.winds) == 18
    r = replay_check(sobs, U, Y, tmp_path, cusum=cus, wind0=16.0)
    assert r["bit_identical"] and r["alarms_identical"] and r["status_identical"]
    assert r["fits_256k_flash_64k_ram"] and r["linked_flash_bytes"] == FLASH_BYTES
    assert r["flash_bytes"] <= FLASH_BYTES and r["ram_bytes_with_stack"] <= RAM_BYTES
    out = np.fromfile(tmp_path / "outputs.bin", dtype=RECORD_SCHED)
    assert out["alarm"][2200:].any()
