#!/usr/bin/env python3
"""The moments of the rz operators on a unit lattice of rings, ring by ring from the axis: what
the plain (uncorrected) r-weighted velocity gradient of continuity returns for a linear field,
sum_j V_j (r_j / r_i) (x_i - x_j)_a (-dW/dx_a), in r and in z, and the hoop factor grad(eta) /
rho of the momentum sum (rates.cpp), beside the planar 2d and 3d lattice moments. Gaussian
kernel cut at `support` h, spacing = h, mirror ghosts across the axis (rings at r = (k + 1/2) h).

Usage: /usr/bin/python3 bench/rz_axis_moments.py [support]   (default 2)
"""
import itertools, math, sys


def lattice_moment(dim, support):
    norm = math.pi ** (-dim / 2)
    m = 0.0
    for c in itertools.product(range(-4, 5), repeat=dim):
        r2 = sum(x * x for x in c)
        if 0 < r2 < support * support:
            m += 2 * norm * math.exp(-r2) * c[0] * c[0]
    return m


def ring_moments(k, support):
    ri = k + 0.5
    m_rr = m_zz = hoop = 0.0
    for j in range(0, 8):
        for side in (1, -1):  # the ring and its mirror ghost at -r_j
            rj = side * (j + 0.5)
            for dz in range(-4, 5):
                dr = ri - rj
                r2 = dr * dr + dz * dz
                if r2 == 0 or r2 >= support * support:
                    continue
                f = 2 * math.exp(-r2) / math.pi  # -dW/dx / x for the 2d Gaussian, h = 1
                w = abs(rj) / ri
                m_rr += w * f * dr * dr
                m_zz += w * f * dz * dz
                hoop -= abs(rj) * f * dr  # sum_j m_j r_j d_r W / rho, d_r W = -f (r_i - r_j)
    return m_rr, m_zz, hoop


def main(support):
    print("support %.2g h: planar lattice moment 2d %.3f, 3d %.3f" % (support, lattice_moment(2, support),
                                                                      lattice_moment(3, support)))
    print("| ring | r / h | continuity r-r moment | z-z moment | hoop factor grad(eta) / rho |")
    print("|---|---|---|---|---|")
    for k in range(5):
        rr, zz, hf = ring_moments(k, support)
        print("| %d | %.1f | %.3f | %.3f | %.3f |" % (k, k + 0.5, rr, zz, hf))


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 2.0)
