#!/usr/bin/env python3
"""Two threads give the same pixels as one, on a scene where that is easy to get wrong.

A lattice of 2000 small plastic spheres (20 x 5 x 20, seen from above at an angle, 640 x
480, 4 x 4 samples): each sphere is diced into several grids that reach several buckets
and overlap a little along their edges, and with two workers the grids a bucket gets from
its neighbours arrive in an order that changes from run to run. The image is written as
floats and rendered once with `-t 1` and then several times with `-t 2`; every file must
be byte-identical to the first. (When the order of arrival decided ties, about one
two-thread run in four differed.)

  threads_test.py --work DIR [--runs N]
$RIBBON_BIN gives ribbon.
"""
import argparse
import filecmp
import os
import subprocess
import sys

BIN = os.environ.get("RIBBON_BIN", "")


def scene(image):
    lines = [f'Display "{image}" "file" "rgba"', "Format 640 480 1", "PixelSamples 4 4",
             'Quantize "rgba" 0 0 0 0', 'Projection "perspective" "fov" 40', "Translate 0 0 12",
             "Rotate -30 1 0 0", "WorldBegin",
             'LightSource "distantlight" 1 "intensity" 1 "from" [-1 1 -1] "to" [0 0 0]',
             'LightSource "ambientlight" 2 "intensity" 0.1',
             'Surface "plastic" "Ks" 0.5 "roughness" 0.1']
    for i in range(20):
        for j in range(5):
            for k in range(20):
                x, y, z = -4.75 + 0.5 * i, -1.0 + 0.5 * j, -4.75 + 0.5 * k
                lines.append(f"AttributeBegin Color [{i / 19:.3f} {k / 19:.3f} {j / 4:.3f}] "
                             f"Translate {x:.2f} {y:.2f} {z:.2f} Sphere 0.22 -0.22 0.22 360 AttributeEnd")
    lines.append("WorldEnd")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--work", required=True)
    parser.add_argument("--runs", type=int, default=6, help="two-thread renders")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    ribbon = os.path.join(BIN, "ribbon")
    images = []
    for run in range(args.runs + 1):
        threads = 1 if run == 0 else 2
        image = f"t{threads}-{run}.tif"
        rib = os.path.join(args.work, f"run{run}.rib")
        with open(rib, "w") as f:
            f.write(scene(image))
        p = subprocess.run([ribbon, "-t", str(threads), rib], cwd=args.work, capture_output=True, text=True,
                           timeout=300)
        if p.returncode != 0:
            print(f"FAIL: ribbon -t {threads} exited {p.returncode}: {p.stderr}")
            return 1
        images.append(os.path.join(args.work, image))
    differ = [os.path.basename(im) for im in images[1:] if not filecmp.cmp(images[0], im, shallow=False)]
    if differ:
        print(f"FAIL: {len(differ)} of {args.runs} two-thread images differ from the one-thread image: "
              f"{', '.join(differ)} (in {args.work})")
        return 1
    print(f"PASS: {args.runs} two-thread images are byte-identical to the one-thread image")
    return 0


if __name__ == "__main__":
    sys.exit(main())
