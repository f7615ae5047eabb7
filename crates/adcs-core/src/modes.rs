//! Mode manager: detumble → sun acquisition → pointing, and safe mode.
