"""fowtfd's linear model of the imported VolturnUS-S deck against OpenFAST's linearizations.

Reads every committed reference (``tests/data/openfast/lin/lin_*.h5``, made by
``linearize_runs.py``), linearizes fowtfd's model of the imported deck at the same winds
(:func:`fowtfd.studies.openfast_linear.compare_linearizations`) and writes ``results.json``,
``tables.md`` (the mode and Bode tables of docs/openfast_linearization.md) and a Campbell-style
figure of the matched modes over wind speed.

    fowtfd import openfast tests/data/iea15mw_v4/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.fst --out CFG --identify
    python benchmarks/openfast/linear_comparison.py --config CFG/fowtfd.toml --out results/openfast_linear \
        [--figure docs/figures/openfast_linear_campbell.png]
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
    ax.plot([], [], "x", color="k", label="fowtfd (rigid)")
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
            "## OpenFAST's tower and blade modes (deck DOFs)", *flexible_rows(res), ""]
    (out / "tables.md").write_text("\n".join(text))
    print("\n".join(text))
    if opts.figure:
        campbell(res, Path(opts.figure))
    return 0


if __name__ == "__main__":
    sys.exit(main())
