//! Flight-software harness: runs adcs-core in the loop.
