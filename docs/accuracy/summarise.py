"""The 1 % tables of docs/ACCURACY.md from docs/accuracy/*/map.csv: for each T, grid and model,
per eps0 the largest lambda up to which |J_linear / J_nonlinear - 1| <= 1 % at every grid point
from the smallest lambda (- : not even at the smallest), and the status counts. At the optimal
departure (docs/accuracy/optimal/) also each linear theory's own optimum against the nonlinear
optimum ("(own optimum)" rows)."""
import csv, os, sys

MODELS = ["elliptic_linear", "tschauner_hempel", "rotating_frame_exact", "rotating_frame_seed", "elements"]
here = sys.argv[1]


def columns(rows):
    """(label, CSV column) of each model's relative error at the nonlinear tau0 and, where the map
    has them (tau0: optimal), of each linear theory's own optimal departure against the nonlinear
    optimum (label "<model> (own optimum)")."""
    out = [(m, f"linear_models.{m}.relative_error") for m in MODELS]
    out += [(f"{m} (own optimum)", f"linear_models.{m}.optimum.relative_error") for m in MODELS
            if f"linear_models.{m}.optimum.relative_error" in rows[0]]
    return out
for grid, title in [("small", "lambda in [0.001, 0.05], eps0 in [0, 0.1]"),
                    ("full", "lambda in [0.001, 0.5], eps0 in [0, 0.4]")]:
    print(f"\n### Grid {title} (11 x 11)\n")
    first = True
    for name in ["T0.5", "Tpi", "T2pi", "T4pi"]:
        rows = list(csv.DictReader(open(os.path.join(here, f"{name}_{grid}", "map.csv"))))
        eps = sorted({float(r["eps0"]) for r in rows})
        if first:
            print("| T | model | " + " | ".join(f"{e:g}" for e in eps) + " |")
            print("|---|---|" + "---|" * len(eps))
            first = False
        for m, col in columns(rows):
            cells = []
            for e in eps:
                line = sorted((r for r in rows if float(r["eps0"]) == e), key=lambda r: float(r["lambda"]))
                best = "-"
                for r in line:
                    if r["status"] == "optimal" and r[col] != "" and abs(float(r[col])) <= 0.01:
                        best = r["lambda"]
                    else:
                        break
                cells.append(best)
            print(f"| {name[1:]} | {m} | " + " | ".join(cells) + " |")
    print()
    for name in ["T0.5", "Tpi", "T2pi", "T4pi"]:
        rows = list(csv.DictReader(open(os.path.join(here, f"{name}_{grid}", "map.csv"))))
        counts = {}
        for r in rows:
            counts[r["status"]] = counts.get(r["status"], 0) + 1
        cont = sum(r["continued"] == "1" for r in rows)
        print(f"- T = {name[1:]}: " + ", ".join(f"{v} {k}" for k, v in counts.items()) +
              f"; homotopy used at {cont}; max Newton iterations "
              f"{max(int(r['summary.iterations']) for r in rows)}; max terminal residual "
              f"{max(float(r['pmp_checks.terminal_residual']) for r in rows):.2g}")
