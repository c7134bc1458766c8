"""PySPH's solid_mech.taylor_bar example at another particle spacing (issue 19 item 6).

The example has no command-line option for its spacing: dx = dy = 0.384848 mm, h = 2 dx and the
particle mass are module constants. This runs the example unchanged except for those constants,
scaled by --dx-factor F (dx = F * 0.384848 mm; h = hdx * dx; m = rho0 dx dy; the wall force's
deltap = dx follows, since the example reads the module's dx when it builds its equations).
Everything else (plane-strain steel bar, 7.6 mm x 25.4 mm, 200 m/s, dt = 1 ns, PySPH's own
options such as --tf) is the example's. At the end it prints one line

  RESULT dx_factor F dx ... particles N steps S time T length L width W

with L = max y - min y and W = max x - min x of the bar's particle centres (m), from the last
output file; the solver's own loop time is PySPH's "Run took" line in the log.

  OMP_NUM_THREADS=1 .venv/bin/python pysph-taylor-bar-res.py --dx-factor 2 --tf 2.5e-5 \
      --pfreq 1000000000 -d out/pysph-f2
"""
import glob
import os
import sys

import pysph.examples.solid_mech.taylor_bar as tb


def main():
    argv = sys.argv[1:]
    factor = 1.0
    if "--dx-factor" in argv:
        i = argv.index("--dx-factor")
        factor = float(argv[i + 1])
        del argv[i:i + 2]
    tb.dx = tb.dy = 0.000384848 * factor
    tb.h = tb.hdx * tb.dx
    tb.m0 = tb.dx * tb.dy * tb.r0
    sys.argv = [sys.argv[0]] + argv
    app = tb.TaylorBar(fname="taylor_bar")
    app.run()

    from pysph.solver.utils import load
    files = sorted(glob.glob(os.path.join(app.output_dir, "taylor_bar_*.npz")),
                   key=lambda f: int(f.rsplit("_", 1)[1].split(".")[0]))
    data = load(files[-1])
    bar = data["arrays"]["bar"]
    x, y = bar.get("x"), bar.get("y")
    print(f"RESULT dx_factor {factor} dx {tb.dx:.6e} particles {len(x)} "
          f"steps {int(data['solver_data']['count'])} time {float(data['solver_data']['t']):.6e} "
          f"length {y.max() - y.min():.6e} width {x.max() - x.min():.6e}", flush=True)


if __name__ == "__main__":
    main()
