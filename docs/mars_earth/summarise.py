"""Figures of docs/VALIDATION.md "Figs. 3.19-3.20" from docs/mars_earth/*/map.csv: per map, the
nonlinear J range (kW/kg) and its minimum's departure angle, and each linear theory's largest
relative error against the nonlinear J over the 48 departures (tau0 = 2 pi repeats tau0 = 0)."""
import csv, math, os, sys
here = sys.argv[1] if len(sys.argv) > 1 else "docs/mars_earth"
models = ["elements", "rotating_frame_seed", "rotating_frame_exact", "elliptic_linear", "tschauner_hempel"]
print("| map | nonlinear J (kW/kg) | minimum at (deg) | " + " | ".join(models) + " |")
print("|---|---|---|" + "---|" * len(models))
for name in ["fig319_90d", "fig320_90d", "fig320_180d", "fig320_270d"]:
    rows = [r for r in csv.DictReader(open(os.path.join(here, name, "map.csv"))) if r["status"] == "optimal"][:-1]
    js = [float(r["J_SI"]) for r in rows]
    k = js.index(min(js))
    ang = "departure_argument_of_latitude" if name.startswith("fig319") else "departure_true_anomaly"
    at = math.degrees(float(rows[k][ang])) % 360
    cells = []
    for m in models:
        e = [float(r[f"linear_models.{m}.relative_error"]) for r in rows if r[f"linear_models.{m}.relative_error"] != ""]
        lo, hi = min(e), max(e)
        cells.append(f"{100 * lo:+.1f} to {100 * hi:+.1f} %")
    print(f"| {name} ({len(rows)} optimal) | {min(js):.5f} - {max(js):.5f} | {at:.1f} | " + " | ".join(cells) + " |")
