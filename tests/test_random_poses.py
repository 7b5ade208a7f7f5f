"""Random poses: the two implementations agree on poses nobody wrote by hand.

Hypothesis draws every parameter of a model within its slider range and the
comparison is ``armature compare``'s (every part, then the whole model
against the union of OpenSCAD's parts). CI runs ARMATURE_RANDOM_POSES
examples per model (default 3, derandomized so a run is repeatable); set it
higher for a longer hunt (then examples are random and new each run).
Scene sizes (a traffic scene's ``count``, a whole number outside the Joints
tab) are drawn from their two smallest values, so a run stays bounded: the
fixed poses cover ten cars.
"""

import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from armature import compare, joints, models, poses

EXAMPLES = int(os.environ.get("ARMATURE_RANDOM_POSES", "3"))


def pose_strategy(model):
    """A strategy for complete, valid poses of ``model``."""
    fields = {}
    for p in joints.parameters(model):
        if p.tab != joints.JOINT_TAB and p.step is not None and float(p.step).is_integer():
            fields[p.name] = st.integers(int(p.minimum), min(int(p.maximum), int(p.minimum) + 1)).map(float)
        else:
            fields[p.name] = st.floats(p.minimum, p.maximum, allow_nan=False).map(lambda v: round(v, 3))
    return st.fixed_dictionaries(fields)


@pytest.mark.parametrize("model", models.names())
def test_random_poses_agree(model):
    @settings(max_examples=EXAMPLES, deadline=None, database=None, derandomize="ARMATURE_RANDOM_POSES" not in os.environ,
              suppress_health_check=[HealthCheck.too_slow], print_blob=True)
    @given(pose_strategy(model))
    def check(raw):
        pose = poses.validate(model, "random", raw, "<hypothesis>")
        report = compare.compare_pose(model, pose, "random", whole="parts")
        assert report.ok, f"{raw}\n{report.table()}"

    check()
