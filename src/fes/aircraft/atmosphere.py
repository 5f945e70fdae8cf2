"""International Standard Atmosphere (ISA, ICAO 1993 / US 1976 below 20 km) and air-data relations.

Everything is vectorised: an altitude may be a scalar or an array of any shape (the run index first), and
the result has its shape. Altitudes are geopotential (m); below 3000 m, where RCAM flies, they differ from
geometric altitudes by less than 0.05 %.

Two layers are modelled: the troposphere (lapse rate -6.5 K/km up to 11 km) and the isothermal lower
stratosphere (216.65 K, 11-20 km). Above 20 km the stratospheric formula is extrapolated: no aircraft of
this benchmark flies there, and the trim and envelope checks refuse such points before the physics runs.
"""

from __future__ import annotations

import numpy as np

#: sea-level temperature (K), pressure (Pa) and density (kg/m^3), ISA
T0 = 288.15
P0 = 101325.0
RHO0 = 1.225
#: specific gas constant of dry air (J/(kg K)), ratio of specific heats, standard gravity (m/s^2)
R_AIR = 287.05287
GAMMA = 1.4
G0 = 9.80665
#: troposphere lapse rate (K/m) and tropopause altitude (m)
LAPSE = -0.0065
H_TROPOPAUSE = 11000.0
T_TROPOPAUSE = T0 + LAPSE * H_TROPOPAUSE
#: pressure at the tropopause (Pa)
P_TROPOPAUSE = P0 * (T_TROPOPAUSE / T0) ** (-G0 / (LAPSE * R_AIR))
#: sea-level speed of sound (m/s), the reference of calibrated airspeed
A0 = float(np.sqrt(GAMMA * R_AIR * T0))


def temperature(altitude) -> np.ndarray:
    """Static air temperature (K) at geopotential ``altitude`` (m)."""
    h = np.asarray(altitude, dtype=float)
    return np.where(h < H_TROPOPAUSE, T0 + LAPSE * h, T_TROPOPAUSE)


def pressure(altitude) -> np.ndarray:
    """Static pressure (Pa) at geopotential ``altitude`` (m)."""
    h = np.asarray(altitude, dtype=float)
    h_low = np.minimum(h, H_TROPOPAUSE)
    p_low = P0 * ((T0 + LAPSE * h_low) / T0) ** (-G0 / (LAPSE * R_AIR))
    p_high = P_TROPOPAUSE * np.exp(-G0 * (h - H_TROPOPAUSE) / (R_AIR * T_TROPOPAUSE))
    return np.where(h < H_TROPOPAUSE, p_low, p_high)


def density(altitude) -> np.ndarray:
    """Air density (kg/m^3) at geopotential ``altitude`` (m).

    Computed as ``RHO0 * (p / P0) * (T0 / T)``, the gas law anchored at the standard's sea-level density
    1.225 kg/m^3 (so sea level gives RCAM's constant exactly; ``p / (R T)`` differs by 2e-8 kg/m^3).
    """
    return RHO0 * (pressure(altitude) / P0) * (T0 / temperature(altitude))


def speed_of_sound(altitude) -> np.ndarray:
    """Speed of sound (m/s) at geopotential ``altitude`` (m)."""
    return np.sqrt(GAMMA * R_AIR * temperature(altitude))


def isa(altitude) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(temperature K, pressure Pa, density kg/m^3, speed of sound m/s)`` at ``altitude`` (m)."""
    t = temperature(altitude)
    p = pressure(altitude)
    return t, p, RHO0 * (p / P0) * (T0 / t), np.sqrt(GAMMA * R_AIR * t)


def mach(tas, altitude) -> np.ndarray:
    """Mach number of true airspeed ``tas`` (m/s) at ``altitude`` (m)."""
    return np.asarray(tas, dtype=float) / speed_of_sound(altitude)


def impact_pressure(tas, altitude) -> np.ndarray:
    """Pitot impact pressure q_c (Pa) of ``tas`` (m/s) at ``altitude`` (m), isentropic (subsonic) flow."""
    m = mach(tas, altitude)
    # (1 + x)^k - 1 as expm1(k log1p(x)): no cancellation at low Mach, so derivatives stay smooth
    return pressure(altitude) * np.expm1(GAMMA / (GAMMA - 1.0) * np.log1p(0.5 * (GAMMA - 1.0) * m**2))


def cas_from_tas(tas, altitude) -> np.ndarray:
    """Calibrated airspeed (m/s) from true airspeed ``tas`` (m/s) at ``altitude`` (m).

    The compressible (Saint-Venant) relation: the airspeed that gives the same impact pressure at sea level
    in the standard atmosphere. Valid for subsonic flight (Mach < 1), which covers every aircraft model of
    FES; a supersonic pitot would need the Rayleigh formula.
    """
    qc = impact_pressure(tas, altitude)
    k = (GAMMA - 1.0) / GAMMA
    return A0 * np.sqrt(2.0 / (GAMMA - 1.0) * np.expm1(k * np.log1p(qc / P0)))


def tas_from_cas(cas, altitude) -> np.ndarray:
    """True airspeed (m/s) from calibrated airspeed ``cas`` (m/s) at ``altitude`` (m); the inverse of
    :func:`cas_from_tas` (subsonic)."""
    cas = np.asarray(cas, dtype=float)
    g = GAMMA
    qc = P0 * np.expm1(g / (g - 1.0) * np.log1p(0.5 * (g - 1.0) * (cas / A0) ** 2))
    p = pressure(altitude)
    m = np.sqrt(2.0 / (g - 1.0) * np.expm1((g - 1.0) / g * np.log1p(qc / p)))
    return m * speed_of_sound(altitude)
