//! Attitude determination: TRIAD, QUEST, MEKF and sensor processing.
