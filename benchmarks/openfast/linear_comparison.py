"""fowtfd's linear model of the imported VolturnUS-S deck against OpenFAST's linearizations.

Reads every committed reference (``tests/data/openfast/lin/lin_*.h5``, made by
``linearize_runs.py``), linearizes fowtfd's model of the imported deck at the same winds
(:func:`fowtfd.studies.openfast_linear.compare_linearizations`) and writes ``results.json``,
``tables.md`` (the mode and Bode tables of docs/openfast_linearization.md) and a Campbell-style
figure of the matched modes over wind speed.

    fowtfd import openfast tests/data/iea15mw_v4/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.fst --out CFG --identify
    python benchmarks/openfast/linear_comparison.py --config CFG/fowtfd.toml --out results/openfast_linear \
        [--figure docs/figures/openfast_linear_campbell.png] [--parts]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy: one BLAS thread (2 cores shared)

REPO = Path(__file__).resolve().parents[2]


def bode_rows(results) -> list[str]:
    rows = [("| U [m/s] | OpenFAST DOFs | path | max abs difference [dB] | at [Hz] | median [dB] | "
            "max where OpenFAST's is within 40 dB of its peak [dB] |"), "|" + " --- |" * 7]
    for r in results:
        for p, b in r["bode"].items():
            if p == "frequency_hz":
                continue
            rows.append(f"| {r['wind_speed_m_s']:g} | {r['variant']} | {p} | "
                        f"{b['max_abs_difference_db']:.1f} | {b['frequency_of_max_hz']:.3f} | "
                        f"{b['median_abs_difference_db']:.2f} | "
                        f"{b['max_abs_difference_db_significant']:.1f} |")
    return rows


def reference_rows(data: Path) -> list[str]:
    man = json.loads((data / "manifest.json").read_text())
    rows = [("| file | U [m/s] | DOFs | states | azimuths | TMax [s] | OpenFAST wall [s] | "
            "rotor speed [rpm] | size [kB] |"), "|" + " --- |" * 9]
    for c in sorted(man["cases"].values(), key=lambda c: (c.get("variant", ""), c["wind_speed_m_s"])):
        rows.append(f"| {c['file']} | {c['wind_speed_m_s']:g} | {c.get('variant', 'rigid' if c['rigid'] else 'deck')} "
                    f"| {c['n_states']} | {c['n_lin']} | {c['tmax_s']:g} | "
                    f"{c['wall_time_openfast_s']:.0f} | {c['rotor_speed_rpm']:.3f} | "
                    f"{c['size_bytes'] / 1e3:.0f} |")
    rows.append(f"\nTotal {man['total_size_bytes'] / 1e6:.2f} MB.")
    return rows


def flexible_rows(results) -> list[str]:
    rows = ["| U [m/s] | OpenFAST DOFs | mode | OpenFAST f [Hz] | OpenFAST zeta |",
            "|" + " --- |" * 5]
    for r in results:
        for m in r["openfast_flexible_modes"]:
            rows.append(f"| {r['wind_speed_m_s']:g} | {r['variant']} | {m['name']} | "
                        f"{m['frequency_hz']:.4f} | "
                        f"{m['damping_ratio']:.4f} |")
    return rows


def tower_rows(results) -> list[str]:
    rows = [("| U [m/s] | OpenFAST DOFs | mode | OpenFAST f [Hz] | fowtfd f [Hz] | error | "
             "OpenFAST zeta | fowtfd zeta |"), "|" + " --- |" * 8]
    for r in results:
        for name, of_name in (("tower_fa1", "tower FA1"), ("tower_ss1", "tower SS1")):
            of = next((m for m in r["openfast_flexible_modes"] if m["name"] == of_name), None)
            fw = next((m for m in r.get("fowtfd_tower_modes", []) if m["name"] == name), None)
            if of is None or fw is None:
                continue
            rows.append(f"| {r['wind_speed_m_s']:g} | {r['variant']} | {name} | "
                        f"{of['frequency_hz']:.4f} | {fw['frequency_hz']:.4f} | "
                        f"{100 * (fw['frequency_hz'] / of['frequency_hz'] - 1):+.1f} % | "
                        f"{of['damping_ratio']:.4f} | {fw['damping_ratio']:.4f} |")
    return rows


#: the parts printed by :func:`parts_rows` (key, label, format)
PARTS = (("rotor_inertia_kg_m2", "rotor inertia [kg m^2]"), ("dQ_dOmega_Nms", "dQ/dOmega [N m s]"),
         ("dQ_dU_Ns", "dQ/dU [N s]"), ("dQ_dpitch_Nm", "dQ/dpitch [N m/rad]"),
         ("dT_dOmega_Ns", "dT/dOmega [N s]"), ("dT_dU_Ns_m", "dT/dU [N s/m]"),
         ("dT_dpitch_N", "dT/dpitch [N/rad]"))


def parts_rows(config, data: Path, ident_path) -> list[str]:
    """Each part of the two models at the deck-DOF winds (:mod:`fowtfd.studies.openfast_parts`)."""
    import numpy as np

    from fowtfd.identify import load_identification
    from fowtfd.studies.openfast_linear import fowtfd_model, load_reference
    from fowtfd.studies.openfast_parts import parts

    ident = load_identification(ident_path)
    hydro = REPO / "tests" / "data" / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi" / "HydroData"
    rows = ["| U [m/s] | part | OpenFAST | fowtfd | difference |", "|" + " --- |" * 5]
    swaps = ["| U [m/s] | model | pitch f [Hz] | pitch zeta | roll f | yaw f | yaw zeta | rotor f |",
             "|" + " --- |" * 8]
    for u in (8, 12, 16, 20):
        ref = load_reference(data / f"lin_{u}.h5")
        p = parts(ref, fowtfd_model(config, ref, ident=ident),
                  hydro / "IEA-15-240-RWT-UMaineSemi.ss", ident.radiation.C, config)
        o, f = p["openfast"], p["fowtfd"]
        items = [(lab, o[k], f[k]) for k, lab in PARTS]
        for i, d in enumerate(("surge", "sway", "heave", "roll", "pitch", "yaw")):
            items += [(f"M {d}", o["M"][i, i], f["M"][i, i]), (f"K {d}", o["K"][i, i], f["K"][i, i]),
                      (f"C {d}", o["C"][i, i], f["C"][i, i]),
                      (f"K mooring {d} (OpenFAST inferred)", o["K_mooring_inferred"][i, i],
                       f["K_mooring"][i, i])]
        for lab, a, b in items:
            rows.append(f"| {u} | {lab} | {a:.4g} | {b:.4g} | "
                        f"{100 * (b - a) / abs(a) if a else np.nan:+.1f} % |")
        for name, m in p["swaps"].items():
            def g(d, k, m=m):
                return f"{m[d][k]:.4f}" if d in m else "-"
            swaps.append(f"| {u} | {name} | {g('pitch', 0)} | {g('pitch', 1)} | {g('roll', 0)} | "
                         f"{g('yaw', 0)} | {g('yaw', 1)} | {g('rotor', 0)} |")
    return rows + [""] + swaps


def campbell(results, path: Path) -> None:
    """Natural frequency over wind: OpenFAST's modes matched by shape (deck DOFs: filled; the
    rigid/notower diagnosis: hollow), fowtfd's (x), OpenFAST's tower and blade modes (grey)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5.5))
    colours = {}
    shift = {"deck": 0.0, "rigid": 0.3, "notower": 0.45, "noblade": 0.6}
    top = max(q["wind_speed_m_s"] for q in results)
    for r in results:
        u, deck = r["wind_speed_m_s"], r["variant"] == "deck"
        for m in r["modes"]:
            c = colours.setdefault(m["mode"], f"C{len(colours)}")
            if deck:
                ax.plot(u - 0.3, m["fowtfd_frequency_hz"], "x", color=c, ms=7)
            if m["openfast_name"] is not None:
                ax.plot(u + shift.get(r["variant"], 0.6), m["openfast_frequency_hz"], "o",
                        color=c, mfc=c if deck else "none", ms=6)
        for m in r["openfast_flexible_modes"] if deck else []:
            ax.plot(u, m["frequency_hz"], "^", color="0.45", ms=5)
            if u == top:
                ax.annotate(m["name"], (u, m["frequency_hz"]), fontsize=6, xytext=(6, 0),
                            textcoords="offset points", va="center")
    for name, c in colours.items():
        ax.plot([], [], "-", color=c, label=name)
    ax.plot([], [], "o", color="k", label="OpenFAST, deck DOFs")
    ax.plot([], [], "o", color="k", mfc="none", label="OpenFAST, rigid / notower (diagnosis)")
    ax.plot([], [], "^", color="0.45", label="OpenFAST tower and blade (MBC)")
    ax.plot([], [], "x", color="k", label="fowtfd (flexible tower, rigid blades)")
    ax.set_yscale("log")
    ax.set_xlabel("mean wind speed [m/s]")
    ax.set_ylabel("natural frequency |lambda|/2 pi [Hz]")
    ax.set_title("VolturnUS-S: OpenFAST 4.1.2 linearization vs fowtfd, modes matched by shape")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="lower right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    sys.path.insert(0, str(REPO))
    from fowtfd.config import load_config
    from fowtfd.studies.openfast_linear import compare_linearizations, mode_rows

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True, help="fowtfd.toml of the imported deck")
    ap.add_argument("--ident", default=None, help="ident.h5 (default: beside the config)")
    ap.add_argument("--data", default=str(REPO / "tests" / "data" / "openfast" / "lin"))
    ap.add_argument("--out", default="results/openfast_linear")
    ap.add_argument("--figure", default=None, help="also write the Campbell figure here")
    ap.add_argument("--parts", action="store_true",
                    help="also the part-by-part tables (fowtfd.studies.openfast_parts)")
    opts = ap.parse_args(argv)
    cfg = Path(opts.config)
    ident = opts.ident or str(cfg.parent / "ident.h5")
    res = compare_linearizations(load_config(cfg), opts.data, ident=ident)
    out = Path(opts.out)
    out.mkdir(parents=True, exist_ok=True)
    strip = [{k: v for k, v in r.items() if k != "bode"} | {"bode": {
        p: {k: v for k, v in b.items() if not k.endswith("_db") or k.startswith(("max", "median"))
        or k.endswith("significant")}
        for p, b in r["bode"].items() if p != "frequency_hz"}} for r in res]
    (out / "results.json").write_text(json.dumps(strip, indent=1, default=str) + "\n")
    text = ["## References", *reference_rows(Path(opts.data)), "",
            "## Modes", *mode_rows(res), "", "## Bode", *bode_rows(res), "",
            "## OpenFAST's tower and blade modes (deck DOFs)", *flexible_rows(res), "",
            "## Tower modes, fowtfd against OpenFAST", *tower_rows(res), ""]
    if opts.parts:
        text += ["## Parts (deck DOFs)", *parts_rows(load_config(cfg), Path(opts.data), ident), ""]
    (out / "tables.md").write_text("\n".join(text))
    print("\n".join(text))
    if opts.figure:
        campbell(res, Path(opts.figure))
    return 0


if __name__ == "__main__":
    sys.exit(main())
