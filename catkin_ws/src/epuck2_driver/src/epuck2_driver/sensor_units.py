"""Raw e-puck2 sensor values to SI units (REP 103), with GCtronic's driver's formulas
(reference 1.5, 2 and 3.3; DRV lines cited)."""
import math

GRAVITY = 9.80665
ACCEL_PER_G = 800.0                         # raw accelerometer counts per g (DRV 927-929)
GYRO_RAD_PER_LSB = math.radians(250.0 / 32768.0)   # +-32768 = +-250 deg/s (DRV 56)
PROX_MIN, PROX_MAX = 0.005, 0.05            # [m] the IR proximity ranges (DRV 521-535)
PROX_FOV = 0.26                             # [rad]
TOF_MIN, TOF_MAX = 0.005, 2.0               # [m] (DRV 1041-1058)
TOF_FOV = 0.43                              # [rad]
BATTERY_EMPTY, BATTERY_FULL = 3.4, 4.2      # [V] (DRV 1067-1068)


def acceleration(raw):
    """(x, y, z) [m/s^2] from the raw accelerometer, x and y swapped as GCtronic's driver does
    (the sensor's axes to the robot's)."""
    ax, ay, az = raw
    return tuple(a / ACCEL_PER_G * GRAVITY for a in (ay, ax, az))


def angular_velocity(raw):
    """(x, y, z) [rad/s] from the raw gyro."""
    return tuple(g * GYRO_RAD_PER_LSB for g in raw)


def proximity_range(raw):
    """[m] of one IR proximity reading: 0.5 / sqrt(raw), clamped to PROX_MIN-PROX_MAX (an
    empirical curve; the sensors see a few cm at most)."""
    if raw <= 0:
        return PROX_MAX
    return min(PROX_MAX, max(PROX_MIN, 0.5 / math.sqrt(raw)))


def tof_range(mm):
    """[m] of the time-of-flight sensor, clamped to TOF_MIN-TOF_MAX."""
    return min(TOF_MAX, max(TOF_MIN, mm / 1000.0))


def battery(raw):
    """(voltage [V], fraction 0-1) from the raw ADC value (V = raw / 819.2; the fraction between
    3.4 and 4.2 V, clamped, where GCtronic's is not)."""
    volts = raw / 819.2
    return volts, min(1.0, max(0.0, (volts - BATTERY_EMPTY) / (BATTERY_FULL - BATTERY_EMPTY)))
