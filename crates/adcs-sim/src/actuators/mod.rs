//! Actuator models: magnetorquer rods, reaction wheels.
