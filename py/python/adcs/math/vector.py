"""Vector saturation (``adcs_core::math::vector``), keeping the direction."""

from adcs._adcs import vector_saturate_box as saturate_box
from adcs._adcs import vector_saturate_norm as saturate_norm

__all__ = ["saturate_box", "saturate_norm"]
