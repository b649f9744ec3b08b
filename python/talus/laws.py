"""The paper's laws and material numbers (Langlois et al. 2015), in one place for the Python side.

The C++ side holds the same two laws once each: eq. 8 in engine/params.cpp (eta0_paper, which also sizes the
floor) and eq. 10 in analysis/fits.cpp (fragmentation_law_paper). Scripts import these, never a copy.
"""
import math

import numpy as np

# eq. 8: eta0 = 2.5 a for a <= 3, 3.6 a^0.7 for a >= 3 (Bo = 0, the granular column)
SPLIT_A = 3.0
ETA0_LOW = (2.5, 1.0)      # (k, n) of eta0 = k a^n below the split
ETA0_HIGH = (3.6, 0.7)     # above it
# eq. 10 / Fig. 9: eta / eta0 = alpha + beta Phi^gamma
FRAGMENTATION = (0.4, 0.6, 3.2)
# Staron & Hinch (2005), contact dynamics at Bo = 0: eta ~ 2.5 a (the paper's Fig. 4 grey disks)
STARON_HINCH_K = 2.5
# Fig. 5: eps grows as t^2.7 until t1 ~ 2 tau_ff (phase 1), then as t^0.2 (phase 2)
FINES_EXPONENTS = (2.7, 0.2)
FINES_T1_TFF = 2.0
# sigma_max = rho g H0 with the bulk density rho = 0.8 rho_s (Table 2: 20 % porosity)
BULK_FRACTION = 0.8


def eta0_paper(a):
    """Paper eq. 8: the runout of the granular (Bo = 0) column against its aspect ratio a."""
    a = np.asarray(a, dtype=float)
    lo = ETA0_LOW[0] * a ** ETA0_LOW[1]
    hi = ETA0_HIGH[0] * np.abs(a) ** ETA0_HIGH[1]
    return np.where(a <= SPLIT_A, lo, hi)


def fragmentation_paper(phi):
    """Paper eq. 10: eta/eta0 = 0.4 + 0.6 Phi^3.2."""
    alpha, beta, gamma = FRAGMENTATION
    return alpha + beta * np.asarray(phi, dtype=float) ** gamma


def staron_hinch(a):
    """Contact-dynamics runout of Staron & Hinch (2005), eta ~ 2.5 a."""
    return STARON_HINCH_K * np.asarray(a, dtype=float)


def grain_mass(radius, density):
    """m0, the mass of a sphere of the mean radius R0 [kg]."""
    return 4.0 / 3.0 * math.pi * radius ** 3 * density


def tensile_strength(bo, radius, density, gravity):
    """Paper eq. 7: sigma_T = C / (pi R0^2) = m0 g Bo / (pi R0^2) [Pa]."""
    return grain_mass(radius, density) * gravity * np.asarray(bo, dtype=float) / (math.pi * radius ** 2)


def basal_pressure(H0, density, gravity):
    """Table 2: sigma_max = rho g H0, rho = 0.8 rho_s [Pa]."""
    return BULK_FRACTION * density * gravity * np.asarray(H0, dtype=float)

# The paper's Tables 2 and 4 as printed (R0 = 0.5 m, rho_s = 2500 kg/m^3), for side-by-side tables.
PAPER_TABLE2 = {0.43: (65.0, 150.0, 1.3e6), 0.96: (96.0, 100.0, 1.9e6), 3.18: (175.0, 55.0, 3.4e6),
                16.1: (403.0, 25.0, 7.9e6)}       # a: (H0 [m], L0 [m], sigma_max [Pa])
PAPER_TABLE4 = {10.0: 0.16e6, 50.0: 0.8e6, 100.0: 1.6e6}   # Bo: sigma_T [Pa]
