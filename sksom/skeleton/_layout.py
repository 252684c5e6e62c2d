"""Skeleton layouts: joint names, the kinematic tree, semantic roles and groups."""

import numbers
from dataclasses import dataclass, field

import numpy as np

__all__ = ["SkeletonLayout", "available_layouts", "get_layout", "register_layout"]

ROLES = (
    "origin",
    "left_hip",
    "right_hip",
    "spine",
    "neck",
    "head",
    "left_shoulder",
    "right_shoulder",
    "left_hand",
    "right_hand",
    "left_foot",
    "right_foot",
)
"""Roles that later stages look up by meaning rather than by joint name.

``origin`` is the stomach / hip centre (the ego-centred frame's origin);
``spine`` and ``neck`` give the body's "up" direction. A role is one joint,
or the midpoint of several (:meth:`SkeletonLayout.role_joints`): the hip
centre of a pose estimator that tracks only the two hips.
"""


@dataclass(frozen=True, eq=False)
class SkeletonLayout:
    """Names, kinematic tree, roles and groups of a skeleton's joints.

    Parameters
    ----------
    name : str
        Short name of the layout, such as ``"msr_action3d"``.
    joints : sequence of str
        Joint names in the order of the data's joint axis.
    parents : sequence of int or None, default=None
        Index of each joint's parent; ``None`` (or -1) for a root. Bones are
        the pairs ``(parents[j], j)``. Several roots make a forest (e.g. two
        hands tracked apart); ``parents=None`` gives a layout without bones,
        every joint its own root, for any set of tracked points. Stages that
        need bones (:class:`~sksom.preprocessing.LinkScaler`) leave root
        joints where they are.
    roles : mapping of str to str or tuple of str
        Joint name for each role in :data:`ROLES` the layout has (``origin``,
        ``left_hip``, ``right_hip``, ``spine``, ``neck``, ...), or a tuple of
        joint names for a role that is their midpoint (``"origin":
        ("left_hip", "right_hip")`` on a skeleton without a hip-centre joint).
        Roles not given are inferred from joint names where they match a
        role's name.
    groups : mapping of str to sequence of str
        Named joint groups such as ``"left_arm"``. Groups ``"all"`` and one per
        role are always available.
    max_coordinate : float, default=1e4
        Largest plausible absolute coordinate. sksom's estimators reject
        sequences with finite coordinates beyond it (an int32 overflow, a unit
        error), naming the sequence and frame. The default fits sensor data in
        metres and in millimetres alike; make a copy with another limit with
        ``dataclasses.replace(layout, max_coordinate=...)``.
    n_dims : {2, 3} or None, default=3
        Coordinates per joint: 3 for depth sensors and 3-D pose estimators,
        2 for image keypoints. The skeleton steps reject frames with another
        number of coordinates (2-D keypoints given a 3-D layout would
        otherwise be fitted as if they were something else); ``None`` for
        points of any dimension (:meth:`generic`).

    Examples
    --------
    >>> from sksom.skeleton import SkeletonLayout
    >>> arm = SkeletonLayout(
    ...     "arm", ["shoulder", "elbow", "hand"], [None, 0, 1],
    ...     roles={"origin": "shoulder"}, groups={"forearm": ["elbow", "hand"]},
    ... )
    >>> arm.bones.tolist()
    [[0, 1], [1, 2]]
    >>> arm.indices("forearm").tolist(), arm.index("origin")
    ([1, 2], 0)
    >>> points = SkeletonLayout.generic(4)  # four tracked points, no bones, no roles
    >>> points.joints, points.bones.shape, points.roots.tolist()
    (('j0', 'j1', 'j2', 'j3'), (0, 2), [0, 1, 2, 3])
    >>> hips = SkeletonLayout("hips", ["left_hip", "right_hip"], [None, 0], n_dims=2,
    ...                       roles={"origin": ("left_hip", "right_hip")})
    >>> hips.role_joints("origin").tolist(), hips.n_dims
    ([0, 1], 2)
    """

    name: str
    joints: tuple
    parents: tuple = None
    roles: dict = field(default_factory=dict)
    groups: dict = field(default_factory=dict)
    max_coordinate: float = 1e4
    n_dims: int = 3

    def __post_init__(self):
        joints = tuple(str(j) for j in self.joints)
        if len(set(joints)) != len(joints):
            raise ValueError(f"Layout {self.name!r}: joint names must be unique.")
        given = (None,) * len(joints) if self.parents is None else self.parents
        parents = tuple(-1 if p is None else int(p) for p in given)
        if len(parents) != len(joints):
            raise ValueError(
                f"Layout {self.name!r}: {len(parents)} parents for {len(joints)} joints."
            )
        _check_tree(self.name, parents)
        roles = {r: j if isinstance(j, str) else tuple(j) for r, j in self.roles.items()}
        for role in ROLES:
            if role not in roles and role in joints:
                roles[role] = role
        for role, named in roles.items():
            unknown = [j for j in _role_names(named) if j not in joints]
            if unknown or not named:
                shown = ", ".join(map(repr, unknown)) or "no joint"
                raise ValueError(
                    f"Layout {self.name!r}: role {role!r} names unknown joint {shown}."
                )
        if self.n_dims not in (2, 3, None):
            raise ValueError(
                f"Layout {self.name!r}: n_dims must be 2, 3 or None; got {self.n_dims!r}."
            )
        groups = {g: tuple(members) for g, members in self.groups.items()}
        for group, members in groups.items():
            unknown = [m for m in members if m not in joints]
            if unknown:
                raise ValueError(
                    f"Layout {self.name!r}: group {group!r} names unknown joints {unknown}."
                )
        object.__setattr__(self, "joints", joints)
        object.__setattr__(self, "parents", parents)
        object.__setattr__(self, "roles", roles)
        if not (isinstance(self.max_coordinate, numbers.Real) and self.max_coordinate > 0):
            raise ValueError(
                f"Layout {self.name!r}: max_coordinate must be a positive number; "
                f"got {self.max_coordinate!r}."
            )
        object.__setattr__(self, "groups", groups)

    def __repr__(self):
        return f"SkeletonLayout({self.name!r}, n_joints={self.n_joints}, n_dims={self.n_dims})"

    def __eq__(self, other):
        if not isinstance(other, SkeletonLayout):
            return NotImplemented
        return (
            self.joints, self.parents, dict(self.roles), dict(self.groups), self.n_dims,
        ) == (
            other.joints, other.parents, dict(other.roles), dict(other.groups), other.n_dims,
        )  # fmt: skip

    def __hash__(self):
        return hash((self.joints, self.parents))

    @property
    def n_joints(self):
        return len(self.joints)

    @classmethod
    def generic(cls, n_joints, *, name=None, n_dims=None):
        """A layout of ``n_joints`` points named ``j0, j1, ...``, without bones or roles.

        The layout for tracked points with no skeleton model: stages that
        need bones or roles leave them out or fall back to a generic rule
        (see ``docs/data.md``). By default the points may have any number of
        coordinates.
        """
        if not isinstance(n_joints, numbers.Integral) or n_joints < 1:
            raise ValueError(f"n_joints must be a positive integer, got {n_joints!r}.")
        return cls(
            name or f"generic[{n_joints}]", [f"j{k}" for k in range(n_joints)], n_dims=n_dims
        )

    def check_dims(self, n_coords, *, who):
        """Raise a ValueError unless frames with ``n_coords`` coordinates suit this layout.

        ``who`` names the step (or reader) in the message.
        """
        if self.n_dims is None or n_coords == self.n_dims:
            return
        other = {2: "'coco17', 'body25', 'mediapipe_pose_2d'", 3: "'msr_action3d', 'h36m17'"}
        raise ValueError(
            f"{who}: the frames have {n_coords} coordinates per joint, but layout "
            f"{self.name!r} is {self.n_dims}-D. Pass the layout of the frames: a "
            f"{n_coords}-D one ({other.get(n_coords, 'your own')}, or "
            f"dataclasses.replace(layout, name=..., n_dims={n_coords}) for these joints)."
        )

    @property
    def roots(self):
        """Indices of the joints without a parent (one per tree of the forest)."""
        return np.array([j for j, p in enumerate(self.parents) if p < 0], dtype=np.intp)

    @property
    def root(self):
        """Index of the root joint of a layout with a single kinematic tree."""
        if len(self.roots) != 1:
            raise ValueError(
                f"Layout {self.name!r} has {len(self.roots)} roots; use `roots` for a forest."
            )
        return int(self.roots[0])

    def tree_roots(self):
        """For every joint, the root of its tree."""
        return np.array([self._tree_root(j) for j in range(self.n_joints)], dtype=np.intp)

    def _tree_root(self, joint):
        while self.parents[joint] >= 0:
            joint = self.parents[joint]
        return joint

    @property
    def bones(self):
        """Bones as ``(parent, child)`` index pairs, ordered root to leaves."""
        order = self.topological_order()
        return np.array(
            [(self.parents[j], j) for j in order if self.parents[j] >= 0], dtype=np.intp
        ).reshape(-1, 2)

    @property
    def bone_names(self):
        """Bones as ``"parent-child"`` joint-name strings, in :attr:`bones` order."""
        return [f"{self.joints[p]}-{self.joints[c]}" for p, c in self.bones]

    def topological_order(self):
        """Joint indices ordered so that every parent comes before its children."""
        children = {j: [] for j in range(self.n_joints)}
        for j, p in enumerate(self.parents):
            if p >= 0:
                children[p].append(j)
        order, stack = [], self.roots.tolist()
        while stack:
            j = stack.pop(0)
            order.append(j)
            stack.extend(children[j])
        return np.array(order, dtype=np.intp)

    def index(self, joint):
        """Index of one joint, given by name, role or index.

        A role that is the midpoint of several joints has no one index: a
        ValueError points to :meth:`role_joints`.
        """
        if isinstance(joint, (int, np.integer)):
            if not -self.n_joints <= joint < self.n_joints:
                raise ValueError(
                    f"Joint index {joint} is out of range for layout {self.name!r} "
                    f"with {self.n_joints} joints."
                )
            return int(joint) % self.n_joints
        if joint in self.roles:
            named = self.roles[joint]
            if not isinstance(named, str):
                raise ValueError(
                    f"Role {joint!r} of layout {self.name!r} is the midpoint of "
                    f"{', '.join(named)}, not one joint; use role_joints({joint!r})."
                )
            return self.joints.index(named)
        if joint in self.joints:
            return self.joints.index(joint)
        raise ValueError(
            f"Layout {self.name!r} has no joint or role {joint!r}; joints: "
            f"{', '.join(self.joints)}; roles: {', '.join(self.roles)}."
        )

    def has_role(self, role):
        return role in self.roles

    def role_joints(self, role):
        """Indices of the joints whose midpoint is a role (one joint for most roles).

        Parameters
        ----------
        role : str
            A role, or a joint name (its own index).

        Returns
        -------
        indices : ndarray of int
        """
        named = self.roles.get(role, role)
        return np.array([self.index(j) for j in _role_names(named)], dtype=np.intp)

    def indices(self, selection):
        """Joint indices of a selection.

        Parameters
        ----------
        selection : str, int or sequence of str / int
            A group name (``"left_arm"``, ``"all"``), a joint name, a role, an
            index, or a sequence mixing them. Duplicates are dropped, order is
            kept.

        Returns
        -------
        indices : ndarray of int
        """
        if isinstance(selection, (str, int, np.integer)):
            selection = [selection]
        result = []
        for item in selection:
            if isinstance(item, str) and item == "all":
                result.extend(range(self.n_joints))
            elif isinstance(item, str) and item in self.groups:
                result.extend(self.joints.index(m) for m in self.groups[item])
            else:
                result.append(self.index(item))
        return np.array(list(dict.fromkeys(result)), dtype=np.intp)

    def subset(self, selection, *, name=None):
        """Layout of the selected joints, each attached to its nearest kept ancestor.

        Roles and groups are kept for the joints that remain. Within each tree
        of the layout, a kept joint with no kept ancestor becomes a root; when
        several would, the first kept joint of that tree in tree order is the
        root and the others hang from it. Trees stay apart, so a subset of a
        layout without bones has no bones either.
        """
        kept = self.indices(selection)
        kept_set = set(kept.tolist())
        position = {j: k for k, j in enumerate(kept)}
        order = {j: r for r, j in enumerate(self.topological_order())}
        tree_of = self.tree_roots()
        new_roots = {}
        for j in sorted(kept.tolist(), key=order.__getitem__):
            new_roots.setdefault(tree_of[j], j)
        parents = []
        for j in kept:
            p = self.parents[j]
            while p >= 0 and p not in kept_set:
                p = self.parents[p]
            if p < 0 and j != new_roots[tree_of[j]]:
                p = new_roots[tree_of[j]]
            parents.append(position[p] if p >= 0 else None)
        names = [self.joints[j] for j in kept]
        roles = {r: n for r, n in self.roles.items() if all(j in names for j in _role_names(n))}
        groups = {
            g: [m for m in members if m in names]
            for g, members in self.groups.items()
            if any(m in names for m in members)
        }
        return SkeletonLayout(
            name or f"{self.name}[{len(kept)}]", names, parents, roles, groups,
            self.max_coordinate, self.n_dims,
        )  # fmt: skip

    def feature_names(self, quantities=("x", "y", "z"), joints=None):
        """Feature names ``joint_quantity`` for flattened ``(J, len(quantities))`` frames."""
        joints = self.joints if joints is None else joints
        return np.array([f"{j}_{q}" for j in joints for q in quantities], dtype=object)


def _role_names(named):
    """The joint names of a role: one name, or the names of a midpoint."""
    return (named,) if isinstance(named, str) else tuple(named)


def _check_tree(name, parents):
    for j, p in enumerate(parents):
        if p >= len(parents):
            raise ValueError(f"Layout {name!r}: joint {j} has parent {p}, out of range.")
    for j in range(len(parents)):
        seen, p = {j}, parents[j]
        while p >= 0:
            if p in seen:
                raise ValueError(f"Layout {name!r}: the parents of joint {j} form a cycle.")
            seen.add(p)
            p = parents[p]


_REGISTRY = {}


def register_layout(layout, *, aliases=()):
    """Make a layout available to :func:`get_layout` by its name (and aliases).

    Examples
    --------
    >>> from sksom.skeleton import SkeletonLayout, get_layout, register_layout
    >>> register_layout(SkeletonLayout("two", ["a", "b"], [None, 0]))
    >>> get_layout("two").n_joints
    2
    """
    for key in (layout.name, *aliases):
        _REGISTRY[key.lower()] = layout


def available_layouts():
    """Names of the registered layouts.

    Examples
    --------
    >>> from sksom.skeleton import available_layouts
    >>> {"msr_action3d", "kinect_v1", "kinect_v2", "openni"} <= set(available_layouts())
    True
    """
    return sorted({layout.name for layout in _REGISTRY.values()})


def get_layout(layout):
    """Resolve a layout given as a name or a :class:`SkeletonLayout`.

    Examples
    --------
    >>> from sksom.skeleton import get_layout
    >>> get_layout("msr_action3d").joints[:3]
    ('right_shoulder', 'left_shoulder', 'neck')
    """
    if isinstance(layout, SkeletonLayout):
        return layout
    if isinstance(layout, str) and layout.lower() in _REGISTRY:
        return _REGISTRY[layout.lower()]
    raise ValueError(
        f"Unknown skeleton layout {layout!r}; available: {', '.join(available_layouts())}, "
        "or pass a SkeletonLayout."
    )
