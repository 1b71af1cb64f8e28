"""The one place a robot's topology is defined: parents, children, ancestors and subtrees.

A fixed-base tree of n links numbered parents first: ``parents[i]`` is the 0-based index of the
link that link i hangs from, −1 for the base, and ``parents[i] < i``. A serial chain is the
case ``parents[i] = i − 1``. Every algorithm (Newton–Euler out over parents and in over
children, composite bodies over subtrees, Lagrange and the Jacobians over ancestors, the
numeric references and the Pinocchio twin) reads the tree through :class:`Topology`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

__all__ = ["Topology", "BASE"]

#: the parent index of a link that hangs from the base
BASE = -1


@dataclass(frozen=True)
class Topology:
    """parents: per link its parent's 0-based index (−1: the base), each smaller than the link's."""

    parents: tuple[int, ...]

    def __post_init__(self):
        for i, p in enumerate(self.parents):
            if not (BASE <= p < i):
                raise ValueError(f"link {i}: parent {p} must be -1 (the base) or an earlier link")

    @classmethod
    def serial(cls, n: int) -> "Topology":
        return cls(tuple(range(-1, n - 1)))

    @property
    def n(self) -> int:
        return len(self.parents)

    @property
    def is_serial(self) -> bool:
        return all(p == i - 1 for i, p in enumerate(self.parents))

    def parent(self, i: int) -> int:
        return self.parents[i]

    @cached_property
    def _children(self) -> tuple[tuple[int, ...], ...]:
        out: list[list[int]] = [[] for _ in self.parents]
        for i, p in enumerate(self.parents):
            if p != BASE:
                out[p].append(i)
        return tuple(tuple(c) for c in out)

    def children(self, i: int) -> tuple[int, ...]:
        """The links that hang from link i, in order (i = −1: those on the base)."""
        if i == BASE:
            return tuple(k for k, p in enumerate(self.parents) if p == BASE)
        return self._children[i]

    @cached_property
    def _supports(self) -> tuple[tuple[int, ...], ...]:
        out: list[tuple[int, ...]] = []
        for i, p in enumerate(self.parents):
            out.append((out[p] if p != BASE else ()) + (i,))
        return tuple(out)

    def support(self, i: int) -> tuple[int, ...]:
        """Link i and its ancestors, from the base outward (the joints that move link i)."""
        return self._supports[i]

    def ancestors(self, i: int) -> tuple[int, ...]:
        """The links between the base and link i, from the base outward (i excluded)."""
        return self._supports[i][:-1]

    def is_ancestor(self, a: int, i: int) -> bool:
        """a is link i or one of its ancestors."""
        return a in self._supports[i]

    def related(self, i: int, j: int) -> bool:
        """One of i, j supports the other: M_ij can differ from 0 (6.59)."""
        return self.is_ancestor(i, j) or self.is_ancestor(j, i)

    def subtree(self, i: int) -> tuple[int, ...]:
        """Link i and every link outboard of it, in index order (parents first)."""
        return tuple(k for k in range(i, self.n) if i in self._supports[k])

    @property
    def leaves(self) -> tuple[int, ...]:
        """The links without children (fingertips, feet, the end of a chain)."""
        return tuple(i for i in range(self.n) if not self._children[i])
