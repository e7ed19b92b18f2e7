#!/usr/bin/env python3
"""Long-wave shear response of the central viscous term of Eq. 28 on particle lattices.

For a shear u_x(y), the viscous term of Eq. 28 responds in proportion to
sum_j W'(r_j) x_j^2 y_j^2 / r_j^3 over the neighbours of a particle; the continuum value
is (4 pi / 15) * integral of W'(r) r^3 dr. This prints their ratio for the quintic
kernel with support 3h, for a simple cubic (sc), body-centred cubic (bcc) and
face-centred cubic (fcc) lattice of unit number density, with the shear along the
lattice axes (axis) and along the diagonal of the x-y face (diag).
  python3 bench/viscous_lattice_sum.py
The sc/axis column at h = 1 and 1.5 is what SphViscousOperator checks the engine against.
"""
import math


def dw(r, h):
    q = r / h
    s = 0.0
    if q < 3:
        s -= 5 * (3 - q) ** 4
    if q < 2:
        s += 30 * (2 - q) ** 4
    if q < 1:
        s -= 75 * (1 - q) ** 4
    return s / (120 * math.pi * h ** 4)


def continuum(h, n=200000):
    rc = 3 * h
    total = sum(dw((i + 0.5) * rc / n, h) * ((i + 0.5) * rc / n) ** 3 for i in range(n))
    return total * rc / n * 4 * math.pi / 15


def lattice(spacing, reach, basis):
    return [((i + b[0]) * spacing, (j + b[1]) * spacing, (k + b[2]) * spacing)
            for i in range(-reach, reach + 1) for j in range(-reach, reach + 1)
            for k in range(-reach, reach + 1) for b in basis]


def response(points, h, diagonal):
    s = 0.0
    for x, y, z in points:
        if diagonal:
            x, y = (x + y) / math.sqrt(2), (x - y) / math.sqrt(2)
        r = math.sqrt(x * x + y * y + z * z)
        if 0 < r < 3 * h:
            s += dw(r, h) * x * x * y * y / r ** 3
    return s


def main():
    lattices = {
        "sc": lattice(1.0, 7, [(0, 0, 0)]),
        "bcc": lattice(2 ** (1 / 3), 6, [(0, 0, 0), (0.5, 0.5, 0.5)]),
        "fcc": lattice(4 ** (1 / 3), 5, [(0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5)]),
    }
    print("h/dx  " + "  ".join(f"{name + ' axis':>9} {name + ' diag':>9}" for name in lattices))
    for h in (1.0, 1.1, 1.2, 1.3, 1.5, 2.0):
        c = continuum(h)
        cols = "  ".join(f"{response(p, h, False) / c:9.4f} {response(p, h, True) / c:9.4f}"
                         for p in lattices.values())
        print(f"{h:4.1f}  {cols}")


if __name__ == "__main__":
    main()
