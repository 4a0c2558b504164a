"""An independent reference of the healthy mesh stiffness: the alpha-form potential-energy
integrals (bending, shear, axial), the Hertz term and the Sainsot fillet-foundation term, with
each tooth a cantilever from its base circle, evaluated with scipy's adaptive quad.

Written from the formulas of docs/geometry.md and docs/stiffness.md and nothing
else, so it shares no code, no quadrature and no x-form with the Rust engine it checks.
Default geometry: the reconstructed Table 1 (18/47, m = 3.5 mm, 20 deg, L = 20 mm); `Pair`
takes profile shifts, tip alterations, a dedendum coefficient per gear and a centre distance
(docs/geometry.md), with the foundation's theta_f from the rack and the depth of each cutter's
straight flank (docs/stiffness.md, "Shifted profiles" and "Root of each gear").
"""
import math
from scipy.integrate import quad
from scipy.optimize import brentq

Z1, Z2, M, A0, HA, CS = 18, 47, 3.5e-3, math.radians(20), 1.0, 0.25
L, E, NU, RINT1, RINT2 = 0.02, 206e9, 0.3, 0.015, 0.025

SAINSOT = {  # A, B, C, D, E, F
    "L": (-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045),
    "M": (60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086),
    "P": (-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236),
    "Q": (-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904),
}


def inv(a):
    return math.tan(a) - a


def gear(z, rint, x=0.0, k=0.0, hf=None):
    """One gear cut by the rack (HA, CS) with profile shift x, tip alteration k and the
    dedendum coefficient hf of its basic rack profile (None: HA + CS)."""
    r = M * z / 2
    dedendum = HA + CS if hf is None else hf
    # Where the cutter's straight flank ends (its tip rounding spans CS): HA for the shared rack.
    flank = HA if hf is None else hf - CS
    return dict(z=z, r=r, rb=r * math.cos(A0), ra=r + (HA + x + k) * M, rf=r - (dedendum - x) * M,
                flank=flank,
                a2=math.pi / (2 * z) + 2 * x * math.tan(A0) / z + inv(A0), rint=rint)


PITCH = 2 * math.pi / Z1


class Pair:
    """The operating geometry of a (possibly profile-shifted) pair: working pressure angle from
    inv a_w = inv a0 + 2 (x1 + x2) tan a0 / (z1 + z2) for zero backlash, or from a given centre
    distance, then the start of contact and the contact ratio."""

    def __init__(self, x1=0.0, x2=0.0, k1=0.0, k2=0.0, centre_distance=None, hf1=None, hf2=None):
        self.P, self.G = gear(Z1, RINT1, x1, k1, hf1), gear(Z2, RINT2, x2, k2, hf2)
        a = self.P["r"] + self.G["r"]
        target = inv(A0) + 2 * (x1 + x2) * math.tan(A0) / (Z1 + Z2)
        aw0 = brentq(lambda t: inv(t) - target, 1e-6, math.pi / 2 - 1e-6, xtol=1e-16, rtol=1e-15)
        if centre_distance is None:
            self.A, self.AW = a * math.cos(A0) / math.cos(aw0), aw0
        else:
            self.A, self.AW = centre_distance, math.acos(a * math.cos(A0) / centre_distance)
        P, G = self.P, self.G
        self.S_START = self.A * math.sin(self.AW) - math.sqrt(G["ra"] ** 2 - G["rb"] ** 2)
        self.S_END = math.sqrt(P["ra"] ** 2 - P["rb"] ** 2)
        self.EPS = (self.S_END - self.S_START) / (math.pi * M * math.cos(A0))

    def pair_stiffness(self, tau):
        """Stiffness of one healthy pair, tau = pinion angle since that pair entered contact."""
        P, G = self.P, self.G
        a1p = self.S_START / P["rb"] + tau - P["a2"]
        a1g = math.sqrt(G["ra"] ** 2 - G["rb"] ** 2) / G["rb"] - Z1 / Z2 * tau - G["a2"]
        c = 4 * (1 - NU ** 2) / (math.pi * E * L)
        c += sum(tooth_compliance(P, a1p).values()) + sum(tooth_compliance(G, a1g).values())
        return 1 / c

    def mesh_stiffness(self, theta):
        t = theta % PITCH
        k = self.pair_stiffness(t)
        if t < (self.EPS - 1) * PITCH:
            k += self.pair_stiffness(t + PITCH)
        return k


def tooth_compliance(g, a1):
    a2 = g["a2"]
    den = lambda a: math.sin(a) + (a2 - a) * math.cos(a)
    kb = quad(lambda a: 3 * (1 + math.cos(a1) * ((a2 - a) * math.sin(a) - math.cos(a))) ** 2
              * (a2 - a) * math.cos(a) / (2 * E * L * den(a) ** 3), -a1, a2, epsabs=0, epsrel=1e-13, limit=200)[0]
    ks = quad(lambda a: 1.2 * (1 + NU) * (a2 - a) * math.cos(a) * math.cos(a1) ** 2
              / (E * L * den(a)), -a1, a2, epsabs=0, epsrel=1e-13, limit=200)[0]
    ka = quad(lambda a: (a2 - a) * math.cos(a) * math.sin(a1) ** 2
              / (2 * E * L * den(a)), -a1, a2, epsabs=0, epsrel=1e-13, limit=200)[0]
    rho = CS / (1 - math.sin(A0))
    tf = (math.pi / 2 + 2 * math.tan(A0) * (g["flank"] - rho) + 2 * rho / math.cos(A0)) / g["z"]
    hf = g["rf"] / g["rint"]
    coef = {k: c[0] / tf ** 2 + c[1] * hf ** 2 + c[2] * hf / tf + c[3] / tf + c[4] * hf + c[5]
            for k, c in SAINSOT.items()}
    xc = g["rb"] * (math.cos(a1) + (a1 + a2) * math.sin(a1))
    hc = g["rb"] * ((a1 + a2) * math.cos(a1) - math.sin(a1))
    uf = xc - hc * math.tan(a1) - g["rf"]
    sf = 2 * g["rf"] * tf
    kf = math.cos(a1) ** 2 / (E * L) * (coef["L"] * (uf / sf) ** 2 + coef["M"] * uf / sf
                                         + coef["P"] * (1 + coef["Q"] * math.tan(a1) ** 2))
    return dict(bending=kb, shear=ks, axial=ka, foundation=kf)


STANDARD = Pair()
P, G, A, AW = STANDARD.P, STANDARD.G, STANDARD.A, STANDARD.AW
S_START, S_END, EPS = STANDARD.S_START, STANDARD.S_END, STANDARD.EPS
pair_stiffness = STANDARD.pair_stiffness
mesh_stiffness = STANDARD.mesh_stiffness
