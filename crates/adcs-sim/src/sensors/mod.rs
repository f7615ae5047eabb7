//! Sensor models: magnetometer, gyro, sun sensors, GNSS.
