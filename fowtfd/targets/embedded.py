"""The float32 observer library on an ARM Cortex-M4F, run under QEMU (``make embedded``).

``write_firmware`` puts next to the generated float32 library (:mod:`fowtfd.targets.observer_c`)
everything a bare-metal build needs, written here (no vendor files): ``startup.c`` (the vector
table, the reset handler that enables the FPU, copies ``.data``, zeroes ``.bss``, paints the stack,
calls ``main`` and reports the stack's high-water mark), ``semihost.c`` (ARM semihosting: ``bkpt
0xAB``; open / read / write / close / exit), ``replay_arm.c`` (reads float32 rows ``u y`` from
``inputs.bin`` through the host's file system, writes records ``y_hat z d alarm status`` to
``outputs.bin``), ``link.ld`` (256 kB flash at 0x0, 64 kB RAM at 0x20000000: the part the issue
asks about; the link fails if the program does not fit) and a Makefile.

Board: QEMU's ``mps2-an386`` (ARM's MPS2 FPGA image AN386, a Cortex-M4 with its FPU: code memory
at 0x0, SRAM at 0x20000000).  Flags: ``-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16
-mfloat-abi=hard -O2 -std=c99`` (no contraction into fused multiply-adds, as on the host, so the
two builds add the same terms in the same order) and ``-fno-math-errno`` (``sqrtf`` is one
``vsqrt.f32``).  ``replay_check`` compares the outputs with the host's float32 build of the same
library on the same float32 inputs.

Run: ``fowtfd embedded --out build/embedded --json`` (a paper-study fault run:
16 m/s, the paper's sea, line 1 parting at the fairlead at 1500 s, the detector calibrated as
``fowtfd codegen`` does); needs ``gcc-arm-none-eabi``, ``libnewlib-arm-none-eabi`` and
``qemu-system-arm`` (Debian packages).

``--observer scheduled`` (``both``: the two; ``make embedded``) does the same for the turbulence
study's scheduled observer (:mod:`.scheduled_c`, CasADi's structural model inside, in
float): a class-B fault run (:func:`scheduled_run`), compared with the host's float32 build of
the M4's loops (``-DFOWTFD_SCALAR``); it does not fit 256 kB of flash at the study's grid (61 kB
of tables per grid point), so it is then linked with the board's 4 MB of code memory and the
report says it does not fit.
"""

from __future__ import annotations

import dataclasses
import re
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np

from .. import fd
from ..codegen import STRICT
from ..config import load_config
from ..errors import FowtfdError
from ..fd.cusum import calibrate_cusum
from ..io import atomic_path
from ..linearize import linearize
from ..linearize.reduce import observer_model
from ..models.mooring.faults import Fault, FaultKind
from ..models.simulate import Plant
from ..observer import design_observer
from ..observer.scheduled import ScheduledObserver
from ..runs.signals import SEA, calibration_residuals, measured
from ..runs.turbulent import design_new_observer, turbulent_run
from .observer_c import build, generate
from .scheduled_c import build_scheduled, generate_scheduled, run_compiled

__all__ = ["toolchain_missing", "write_firmware", "build_firmware", "run_on_qemu",
           "replay_check", "paper_run", "scheduled_run", "FLASH_BYTES", "RAM_BYTES",
           "RECORD", "RECORD_SCHED"]

FLASH_BYTES = 256 * 1024
RAM_BYTES = 64 * 1024
STACK_BYTES = 8 * 1024
CC = "arm-none-eabi-gcc"
QEMU = "qemu-system-arm"
MACHINE = "mps2-an386"
ARCH = ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"]
CFLAGS = ["-std=c99", "-O2", *ARCH, "-fno-math-errno", "-ffunction-sections", "-fdata-sections",
          "-Wall", "-Wextra", "-Werror"]

def _link(flash_bytes: int = FLASH_BYTES, stack_bytes: int = STACK_BYTES) -> str:
    """The linker script: ``flash_bytes`` of flash at 0x0 (the 256 kB part; larger only for a
    program that does not fit it, within the board's 4 MB of code memory), 64 kB of RAM at
    0x20000000: the link fails if the program does not fit."""
    return f"""/* fowtfd: Cortex-M4F on QEMU mps2-an386, {flash_bytes // 1024} kB flash / 64 kB RAM. */
ENTRY(Reset_Handler)
MEMORY
{{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = {flash_bytes // 1024}K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = {RAM_BYTES // 1024}K
}}
SECTIONS
{{
    .isr_vector : {{ KEEP(*(.isr_vector)) }} > FLASH
    .text : {{ *(.text*) *(.rodata*) . = ALIGN(4); }} > FLASH
    .ARM.exidx : {{ *(.ARM.exidx*) }} > FLASH
    _sidata = LOADADDR(.data);
    .data : {{ . = ALIGN(4); _sdata = .; *(.data*) . = ALIGN(4); _edata = .; }} > RAM AT > FLASH
    .bss (NOLOAD) : {{ . = ALIGN(4); _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; }} > RAM
    .stack (NOLOAD) : {{ . = ALIGN(8); _sstack = .; . = . + {stack_bytes}; _estack = .; }} > RAM
}}
"""

_SEMIHOST_H = """/* ARM semihosting (the debugger's / QEMU's host services), the few calls the replay needs. */
#ifndef FOWTFD_SEMIHOST_H
#define FOWTFD_SEMIHOST_H
int sh_open(const char *name, int mode);            /* mode 1 "rb", 5 "wb"; -1 on error */
int sh_read(int fd, void *buf, int len);            /* bytes read */
int sh_write(int fd, const void *buf, int len);     /* bytes written */
void sh_close(int fd);
void sh_puts(const char *s);                        /* to the host's stdout */
void sh_put_number(const char *label, unsigned long v);
void sh_exit(int code) __attribute__((noreturn));
#endif
"""

_SEMIHOST_C = r"""#include "semihost.h"

static int sh_call(int op, void *arg) {
    register int r0 __asm__("r0") = op;
    register void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static int sh_len(const char *s) { int n = 0; while (s[n]) ++n; return n; }

int sh_open(const char *name, int mode) {
    int a[3];
    a[0] = (int)name; a[1] = mode; a[2] = sh_len(name);
    return sh_call(0x01, a);
}
int sh_read(int fd, void *buf, int len) {
    int a[3];
    a[0] = fd; a[1] = (int)buf; a[2] = len;
    return len - sh_call(0x06, a);                  /* the call returns the bytes NOT read */
}
int sh_write(int fd, const void *buf, int len) {
    int a[3];
    a[0] = fd; a[1] = (int)buf; a[2] = len;
    return len - sh_call(0x05, a);
}
void sh_close(int fd) { int a[1]; a[0] = fd; sh_call(0x02, a); }
void sh_puts(const char *s) { sh_call(0x04, (void *)s); }
void sh_put_number(const char *label, unsigned long v) {
    char buf[16];
    int i = 15;
    buf[i] = 0;
    do { buf[--i] = (char)('0' + v % 10); v /= 10; } while (v && i > 0);
    sh_puts(label);
    sh_puts(buf + i);
    sh_puts("\n");
}
void sh_exit(int code) {
    /* angel_SWIreason_ReportException: ApplicationExit (0x20026) or RunTimeErrorUnknown */
    sh_call(0x18, (void *)(code == 0 ? 0x20026 : 0x20023));
    for (;;) {}
}
"""

_STARTUP_C = r"""/* Bare-metal start for a Cortex-M4F (written for fowtfd; no vendor startup code). */
#include <stdint.h>
#include "semihost.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _sstack, _estack;
int main(void);
void Reset_Handler(void);
static void Fault_Handler(void) { sh_puts("fault\n"); sh_exit(3); }

#define PAINT 0xC0FFEE11u
#define CPACR (*(volatile uint32_t *)0xE000ED88u)

/* initial SP, reset, NMI, HardFault, MemManage, BusFault, UsageFault, 4 reserved, SVCall,
 * DebugMonitor, reserved, PendSV, SysTick */
__attribute__((section(".isr_vector"), used)) const uint32_t fowtfd_vectors[16] = {
    (uint32_t)&_estack, (uint32_t)Reset_Handler, (uint32_t)Fault_Handler,
    (uint32_t)Fault_Handler, (uint32_t)Fault_Handler, (uint32_t)Fault_Handler,
    (uint32_t)Fault_Handler, 0, 0, 0, 0, (uint32_t)Fault_Handler, (uint32_t)Fault_Handler, 0,
    (uint32_t)Fault_Handler, (uint32_t)Fault_Handler};

void Reset_Handler(void) {
    volatile uint32_t *p;
    const uint32_t *src = &_sidata;
    uint32_t *dst, *sp;
    int rc;
    CPACR |= 0xFu << 20;                      /* CP10, CP11: full access to the FPU */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (dst = &_sdata; dst < &_edata;) *dst++ = *src++;
    for (dst = &_sbss; dst < &_ebss;) *dst++ = 0;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (p = &_sstack; p < sp - 16; ++p) *p = PAINT;       /* the stack below this frame */
    rc = main();
    for (p = &_sstack; p < &_estack && *p == PAINT; ++p) {}
    sh_put_number("stack_high_water_bytes ", (unsigned long)((uint32_t)&_estack - (uint32_t)p));
    sh_exit(rc);
}
"""

_REPLAY_C = r"""/* Replay on the target: float32 rows "u y" from inputs.bin -> records to outputs.bin. */
#include "fowtfd_observer.h"
#include "semihost.h"

#define ROWS 32
#define NIN (FOWTFD_OBSERVER_NU + FOWTFD_OBSERVER_NY)
typedef struct {
    fowtfd_real y_hat[FOWTFD_OBSERVER_NY], z[FOWTFD_OBSERVER_NY], d;
    int alarm, status;
} record_t;

static fowtfd_observer_t obs;             /* static: counted in .bss, not on the stack */
static fowtfd_real in[ROWS][NIN];
static record_t out[ROWS];

int main(void) {
    int fin = sh_open("inputs.bin", 1), fout = sh_open("outputs.bin", 5), got, r;
    long steps = 0;
    if (fin < 0 || fout < 0) { sh_puts("cannot open inputs.bin / outputs.bin\n"); return 1; }
    fowtfd_observer_init(&obs);
    while ((got = sh_read(fin, in, (int)sizeof in) / (int)sizeof in[0]) > 0) {
        for (r = 0; r < got; ++r) {
            record_t *o = &out[r];
            o->status = fowtfd_observer_step(&obs, in[r], in[r] + FOWTFD_OBSERVER_NU, o->y_hat,
                                             o->z, &o->d, &o->alarm);
        }
        if (sh_write(fout, out, got * (int)sizeof out[0]) != got * (int)sizeof out[0]) return 2;
        steps += got;
    }
    sh_close(fin);
    sh_close(fout);
    sh_put_number("steps ", (unsigned long)steps);
    sh_put_number("state_bytes ", fowtfd_observer_size());
    return 0;
}
"""

_REPLAY_SCHED_C = r"""/* Replay on the target: float32 rows "u y" from inputs.bin -> records to outputs.bin. */
#include "fowtfd_sched.h"
#include "semihost.h"
#include "replay_cfg.h"

#define ROWS 32
#define NIN (FOWTFD_SCHED_NU + FOWTFD_SCHED_NY)
typedef struct {
    fowtfd_sched_real y_hat[FOWTFD_SCHED_NY], z[FOWTFD_SCHED_NY], d2, wind_hat, g;
    int alarm, status;
} record_t;

static fowtfd_sched_state obs;            /* static: counted in .bss, not on the stack */
static fowtfd_sched_real in[ROWS][NIN];
static record_t out[ROWS];

int main(void) {
    int fin = sh_open("inputs.bin", 1), fout = sh_open("outputs.bin", 5), got, r;
    long steps = 0;
    if (fin < 0 || fout < 0) { sh_puts("cannot open inputs.bin / outputs.bin\n"); return 1; }
    fowtfd_sched_init(&obs, REPLAY_WIND0);
    while ((got = sh_read(fin, in, (int)sizeof in) / (int)sizeof in[0]) > 0) {
        for (r = 0; r < got; ++r) {
            record_t *o = &out[r];
            o->status = fowtfd_sched_step(&obs, in[r], in[r] + FOWTFD_SCHED_NU, o->y_hat, o->z,
                                          &o->d2, &o->wind_hat, &o->g, &o->alarm);
        }
        if (sh_write(fout, out, got * (int)sizeof out[0]) != got * (int)sizeof out[0]) return 2;
        steps += got;
    }
    sh_close(fin);
    sh_close(fout);
    sh_put_number("steps ", (unsigned long)steps);
    sh_put_number("state_bytes ", (unsigned long)sizeof obs);
    return 0;
}
"""

RECORD = np.dtype([("y_hat", "<f4", (3,)), ("z", "<f4", (3,)), ("d", "<f4"), ("alarm", "<i4"),
                   ("status", "<i4")])
RECORD_SCHED = np.dtype([("y_hat", "<f4", (3,)), ("z", "<f4", (3,)), ("d2", "<f4"),
                         ("wind_hat", "<f4"), ("g", "<f4"), ("alarm", "<i4"), ("status", "<i4")])
#: the board's code memory (QEMU's mps2-an386: 4 MB of SSRAM at 0x0), for programs beyond 256 kB
BOARD_FLASH_BYTES = 4 * 1024 * 1024


def toolchain_missing() -> str | None:
    """Why the embedded build cannot run here (None when it can)."""
    for tool, pkg in ((CC, "gcc-arm-none-eabi"), (QEMU, "qemu-system-arm")):
        if shutil.which(tool) is None:
            return f"{tool} not found (Debian: apt-get install {pkg})"
    probe = subprocess.run([CC, "--specs=nano.specs", "-print-file-name=libc_nano.a"],
                           capture_output=True, text=True)
    if probe.returncode != 0 or not Path(probe.stdout.strip()).is_file():
        return "newlib for arm-none-eabi not found (Debian: libnewlib-arm-none-eabi)"
    return None


def _is_scheduled(obs) -> bool:
    return isinstance(obs, ScheduledObserver)


def write_firmware(obs, out_dir, *, cusum=None, wind0: float | None = None,
                   flash_bytes: int = FLASH_BYTES) -> Path:
    """The float32 library of ``obs`` and the bare-metal replay program around it.  ``obs``:
    the paper's :class:`~fowtfd.observer.Observer` (:mod:`.observer_c`) or a
    :class:`~fowtfd.observer.scheduled.ScheduledObserver` (:mod:`.scheduled_c`, with the
    CUSUM ``cusum`` and the replay started at ``wind0``); ``flash_bytes``: the flash the link
    script gives it."""
    out = Path(out_dir)
    if _is_scheduled(obs):
        generate_scheduled(obs, cusum, out, float32=True)
        v = float(np.median(obs.winds) if wind0 is None else wind0)
        files = {"replay_arm.c": _REPLAY_SCHED_C,
                 "replay_cfg.h": f"#define REPLAY_WIND0 {float(np.float32(v)).hex()}f\n"}
    else:
        generate(obs, out, float32=True)
        files = {"replay_arm.c": _REPLAY_C}
    files.update({"link.ld": _link(flash_bytes), "semihost.h": _SEMIHOST_H,
                  "semihost.c": _SEMIHOST_C, "startup.c": _STARTUP_C})
    for name, text in files.items():
        with atomic_path(out / name) as tmp:
            tmp.write_text(text)
    return out


def _run(cmd, cwd, what, timeout=600):
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    if proc.returncode != 0:
        raise FowtfdError(f"{what} failed ({' '.join(map(str, cmd))}):\n"
                          f"{(proc.stderr or proc.stdout)[-2000:]}")
    return proc


def build_firmware(out_dir, library: str = "fowtfd_observer", *,
                   relink_flash_bytes: int | None = None) -> dict:
    """Cross-compile and link ``replay.elf`` around ``library.c``; its section sizes, the
    functions' static stack (``-fstack-usage``) and whether it fits 256 kB flash / 64 kB RAM.
    ``relink_flash_bytes``: when the link with ``link.ld`` fails (the program does not fit),
    ``link.ld`` is rewritten with that much flash and the same objects are linked again."""
    d = Path(out_dir)
    objs = []
    for src, extra in ((f"{library}.c", ["-pedantic", "-fstack-usage"]),
                       ("replay_arm.c", ["-pedantic", "-fstack-usage"]),
                       ("semihost.c", ["-fstack-usage"]), ("startup.c", [])):
        obj = src.replace(".c", ".o")
        _run([CC, *CFLAGS, *extra, "-c", src, "-o", obj], d, f"compiling {src}", timeout=1800)
        objs.append(obj)
    link = [CC, *ARCH, "-nostartfiles", "--specs=nano.specs", "-T", "link.ld",
            "-Wl,--gc-sections", "-Wl,-Map=replay.map", *objs, "-lm", "-o", "replay.elf"]
    what = "linking replay.elf (it must fit the link script's flash and 64 kB RAM)"
    try:
        _run(link, d, what)
    except FowtfdError:
        if relink_flash_bytes is None:
            raise
        with atomic_path(d / "link.ld") as tmp:
            tmp.write_text(_link(relink_flash_bytes))
        _run(link, d, what)
    sizes = {}
    for line in _run(["arm-none-eabi-size", "-A", "replay.elf"], d, "size").stdout.splitlines():
        parts = line.split()
        if (len(parts) >= 2 and parts[1].isdigit()
                and parts[0] in (".isr_vector", ".text", ".ARM.exidx", ".data", ".bss", ".stack")):
            sizes[parts[0]] = int(parts[1])
    su = {}
    for f in d.glob("*.su"):
        for line in f.read_text().splitlines():
            m = re.match(r"\S+:\d+:\d+:(\w+)\s+(\d+)\s+(\w+)", line)
            if m:
                su[m.group(1)] = int(m.group(2))
    flash = sum(sizes.get(k, 0) for k in (".isr_vector", ".text", ".ARM.exidx", ".data"))
    ram = sizes.get(".data", 0) + sizes.get(".bss", 0) + sizes.get(".stack", 0)
    return {"elf": str(d / "replay.elf"), "sections": sizes, "flash_bytes": flash,
            "ram_bytes_with_stack": ram, "stack_reserved_bytes": sizes.get(".stack", 0),
            "static_stack_bytes": su, "fits_256k_flash_64k_ram": flash <= FLASH_BYTES
            and ram <= RAM_BYTES, "cflags": " ".join(CFLAGS)}


def run_on_qemu(out_dir, U, Y, timeout: float = 1800.0, record=RECORD) -> dict:
    """Write ``U``, ``Y`` as float32 rows to ``inputs.bin``, run ``replay.elf`` on the emulated
    board and read ``outputs.bin`` back (records of ``record``: :data:`RECORD`, or
    :data:`RECORD_SCHED` for the scheduled observer)."""
    d = Path(out_dir)
    rows = np.hstack([np.asarray(U, np.float32), np.asarray(Y, np.float32)])
    with atomic_path(d / "inputs.bin") as tmp:
        tmp.write_bytes(np.ascontiguousarray(rows, "<f4").tobytes())
    (d / "outputs.bin").unlink(missing_ok=True)
    t0 = time.perf_counter()
    proc = _run([QEMU, "-M", MACHINE, "-cpu", "cortex-m4", "-nographic", "-monitor", "none",
                 "-serial", "none", "-semihosting-config", "enable=on,target=native",
                 "-kernel", "replay.elf"], d, "the replay under QEMU", timeout=timeout)
    # QEMU writes the semihosting console (SYS_WRITE0) to its stderr
    report = {k: int(v) for k, v in re.findall(r"(\w+) (\d+)", proc.stdout + proc.stderr)}
    report["qemu_seconds"] = time.perf_counter() - t0
    out = np.fromfile(d / "outputs.bin", dtype=record)
    if len(out) != len(rows):
        raise FowtfdError(f"the target wrote {len(out)} records for {len(rows)} input rows")
    return {"records": out, "report": report}


def replay_check(obs, U, Y, out_dir, *, cusum=None, wind0: float | None = None) -> dict:
    """Build, run under QEMU and compare with the host's float32 library: the largest
    difference of each output relative to the channel's largest magnitude, whether the
    outputs are bit-identical, alarms and status codes.  The scheduled observer's program is
    linked with the board's 4 MB of code memory when it does not fit 256 kB of flash (the
    report says whether it fits)."""
    sched = _is_scheduled(obs)
    d = Path(out_dir)
    lib = "fowtfd_sched" if sched else "fowtfd_observer"
    write_firmware(obs, d, cusum=cusum, wind0=wind0)
    fw = build_firmware(d, lib, relink_flash_bytes=BOARD_FLASH_BYTES if sched else None)
    fw["linked_flash_bytes"] = FLASH_BYTES if fw["flash_bytes"] <= FLASH_BYTES else \
        BOARD_FLASH_BYTES
    U32, Y32 = np.asarray(U, np.float32), np.asarray(Y, np.float32)
    target = run_on_qemu(d, U32, Y32, record=RECORD_SCHED if sched else RECORD)
    rec = target["records"]
    extra = {}
    if sched:       # the host's build of the target's loops: the scalar products (as on the M4,
        # which has no SIMD), not the SSE/AVX ones that regroup the sums by lanes
        v = np.float32(np.median(obs.winds) if wind0 is None else wind0)
        ref = build_scheduled(obs, cusum, float32=True,
                              flags=(*STRICT, "-DFOWTFD_SCALAR")).run(U32, Y32, v)
        keys = ("y_hat", "z", "d2", "wind_hat", "g")
        vec = build_scheduled(obs, cusum, float32=True).run(U32, Y32, v)
        extra["vectorised_host_max_relative_difference"] = {
            k: float(np.max(np.abs(rec[k].astype(float) - vec[k]) / np.maximum(
                np.max(np.abs(vec[k].astype(float)), axis=0), np.finfo(np.float32).tiny)))
            for k in keys}
        extra["vectorised_host_alarms_identical"] = bool(np.array_equal(rec["alarm"],
                                                                        vec["alarm"]))
    else:
        host = build(obs, float32=True)
        host.reset()
        ref = host.run(U32, Y32)
        keys = ("y_hat", "z", "d")
    rel = {}
    for k in keys:
        a, b = rec[k].astype(float), ref[k].astype(float)
        scale = np.maximum(np.max(np.abs(b), axis=0), np.finfo(np.float32).tiny)
        rel[k] = float(np.max(np.abs(a - b) / scale))
    identical = all(np.array_equal(rec[k], ref[k]) for k in keys)
    return {"board": MACHINE, "library": lib,
            "compiler": subprocess.run([CC, "--version"], capture_output=True,
                                       text=True).stdout.splitlines()[0],
            "steps": int(len(rec)), **fw, "stack_high_water_bytes":
            target["report"].get("stack_high_water_bytes"),
            "state_bytes": target["report"].get("state_bytes"),
            "qemu_seconds": target["report"]["qemu_seconds"],
            "max_relative_difference": rel, "target_relative": 1e-5,
            "bit_identical": bool(identical),
            "alarms_identical": bool(np.array_equal(rec["alarm"], ref["alarm"])),
            "status_identical": bool(np.array_equal(rec["status"], ref["status"])),
            "alarms": int(rec["alarm"].sum()),
            "within_target": bool(max(rel.values()) <= 1e-5), **extra}


def paper_run(duration_s: float = 1600.0, fault_time_s: float = 1500.0, seed: int = 1,
              settle_s: float = 200.0):
    """The observer ``fowtfd codegen`` ships (the configured ``[observer] states``, a balanced
    truncation) with its detector (calibrated as ``fowtfd codegen`` does) and the inputs of
    the paper study's load case 1 (line 1 parts at the fairlead)."""
    cfg = load_config()
    obs = design_observer(observer_model(linearize(cfg, 16.0), cfg))   # as fowtfd codegen ships it
    plant = Plant(cfg)
    stats = fd.calibrate(calibration_residuals(cfg, obs, 16.0, seed=seed, plant=plant,
                                               duration_s=duration_s, settle_s=settle_s))
    obs = obs.with_detector(fd.detector_params(stats, 0.01))
    run = plant.run(wind=16.0, duration_s=duration_s, seed=seed, **SEA,
                    faults=(Fault(line=1, kind=FaultKind.FAIRLEAD, magnitude_m=0.0,
                                  time_s=fault_time_s),))
    U, Y = measured(run, obs, seed, 1)
    return obs, U, Y


def scheduled_run(duration_s: float = 1600.0, fault_time_s: float = 1200.0, seed: int = 1,
                  wind: float = 16.0, schedule_winds=range(8, 26), settle_s: float = 200.0,
                  states: int = 0):
    """The turbulence study's new detector (its scheduled observer, designed as the study does
    over ``schedule_winds``, the radar-like preview) with a CUSUM calibrated on one healthy
    class-B run for one false alarm per year (``states``: the observer's, 0 the full model),
    and the inputs of a turbulent run at ``wind``
    in which line 1 parts at the fairlead at ``fault_time_s``: ``(sobs, cusum, U, Y)``."""
    cfg = load_config()
    cfg = dataclasses.replace(cfg, sensors=dataclasses.replace(cfg.sensors, wave_preview="radar"))
    plant = Plant(cfg)
    sobs = design_new_observer(cfg, schedule_winds, states=states)
    k0 = int(round(settle_s / plant.dt))
    _, _, Uc, Yc = turbulent_run(cfg, plant, sobs, wind, seed + 5000, 5000, duration_s)
    cus = calibrate_cusum([run_compiled(sobs, Uc, Yc, wind)["d2"][k0:]], plant.dt,
                          len(sobs.output_names))
    fault = Fault(line=1, kind=FaultKind.FAIRLEAD, magnitude_m=0.0, time_s=fault_time_s)
    _, _, U, Y = turbulent_run(cfg, plant, sobs, wind, seed + 20000, 20000, duration_s,
                               fault=fault)
    return sobs, cus, U, Y


def detection_report(out, dt, fault_time_s, settle_s=200.0) -> dict:
    k = int(round(fault_time_s / dt))
    hits = np.flatnonzero(out["alarm"][k:])
    return {"detection_after_fault_s": float(hits[0] * dt) if len(hits) else None,
            "alarms_before_fault": int(out["alarm"][int(settle_s / dt):k].sum())}
