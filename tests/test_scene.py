"""The scene model's own constructors."""

import numpy as np

from vcm_core.scene import Primitive


def test_primitive_of_arrays_is_the_checked_primitive_without_the_checks():
    v = np.arange(12, dtype=np.float32).reshape(4, 3)
    f = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
    n = np.ones((4, 3), dtype=np.float32)
    fast = Primitive.of_arrays(v, f, 7, n)
    slow = Primitive(v, f, 7, normals=n)
    assert fast == slow and fast.vertices is v and fast.morph_targets == {} and fast.joints is None
    assert fast.morph_targets is not Primitive.of_arrays(v, f).morph_targets  # a dict of its own
