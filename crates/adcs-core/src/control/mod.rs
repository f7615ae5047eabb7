//! Control laws: quaternion feedback, the B-dot family, magnetorquer sun-pointing, momentum management.
