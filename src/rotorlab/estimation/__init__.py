"""rotorlab.estimation: sensors on the model's graph and onboard state estimators.

``SensorSuite`` (rate gyro, accelerometer, magnetometer, attitude, GPS, barometer, rotor speed;
seeded noise, bias, random walk, scale factor, quantisation, saturation, rate, latency);
``KalmanFilter`` (on a linearization), ``ExtendedKalmanFilter``, ``UnscentedKalmanFilter``,
``ComplementaryFilter``; consistency tests ``nees``, ``nis`` and their chi-square bounds.
"""

from .complementary import ComplementaryFilter
from .consistency import chi2_bounds, nees
from .kalman import ExtendedKalmanFilter, KalmanFilter, UnscentedKalmanFilter, discretize, kalman_update
from .manifold import ReducedChart, chart, chart_of
from .sensors import SensorSuite, parse_sensors

__all__ = ["SensorSuite", "parse_sensors", "KalmanFilter", "ExtendedKalmanFilter", "UnscentedKalmanFilter",
           "ComplementaryFilter", "discretize", "kalman_update", "ReducedChart", "chart", "chart_of", "nees", "chi2_bounds"]
