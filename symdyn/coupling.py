"""Mimic joints: the dynamics in the coordinates, from the dynamics of the links.

A joint that mimics another (URDF ``<mimic>``, ``links[i].mimic``) is not a coordinate:
q_i = k_i q_c + o_i for its leader's coordinate c. With every link's joint value written

    q_b = G q + o        (G: links × coordinates; G[i, c] = 1 for coordinate c's own link, k_i for a mimic)

the links' rates and accelerations are G q̇ and G q̈, and virtual work (δq_b = G δq) gives the
coordinates' generalised forces as Gᵀ times the links' (the leader's gains k_i τ_i):

    τ = Gᵀ τ_b(G q + o, G q̇, G q̈),   M = Gᵀ M_b G,   V = Gᵀ V_b,   G = Gᵀ G_b,   F = Gᵀ F_b(G q̇),
    C_m = Gᵀ C_mb G  (Ṁ − 2 C_m = Gᵀ (Ṁ_b − 2 C_mb) G stays skew),   J_f = J_fb G,   J̇_f q̇ = J̇_fb q̇_b,

and the kinetic and potential energies are the links' at (G q + o, G q̇). B and C are the
coefficients of V(q̇) = Gᵀ V_b(G q̇): a pair of links (i, j) on coordinates (c_i, c_j) adds
k_i k_j B_b[:, ij] to B[:, c_i c_j], or to C[:, c] when c_i = c_j = c, and C_b[:, j] adds k_j² to
C[:, c_j].

The links' dynamics are derived as for any tree (:func:`symdyn.derive` on
:meth:`~symdyn.model.Robot.body_robot`); the substitution q_b → G q + o runs over the straight-line
program's definitions, so the coupled program is the links' with the coordinates put in.
"""

from __future__ import annotations

import dataclasses

import sympy as sp

from . import symbols as S
from .model import Robot
from .result import Dynamics, RawTerms, WorkingTerms

__all__ = ["coupled", "Coupling"]


@dataclasses.dataclass(frozen=True)
class Coupling:
    """links' joint values = G q + offsets: per link (coordinate, multiplier, offset), and the
    substitution of the links' symbols (q_b, q̇_b, q̈_b) by the coordinates'."""

    per_link: tuple[tuple[int, sp.Expr, sp.Expr], ...]
    nv: int

    @property
    def subs(self) -> dict[sp.Symbol, sp.Expr]:
        nb = len(self.per_link)
        qb, qdb, qddb = S.joint_symbols(nb)
        q, qd, qdd = S.joint_symbols(self.nv)
        out: dict[sp.Symbol, sp.Expr] = {}
        for i, (c, k, o) in enumerate(self.per_link):
            out[qb[i]], out[qdb[i]], out[qddb[i]] = k * q[c] + o, k * qd[c], k * qdd[c]
        return out

    def matrix(self) -> sp.Matrix:
        """G (links × coordinates)."""
        G = sp.zeros(len(self.per_link), self.nv)
        for i, (c, k, _) in enumerate(self.per_link):
            G[i, c] = k
        return G

    def frames(self, terms, pool):
        """The operational frames' terms (:func:`symdyn.kinematics.operational.frame_terms` of the
        links' chain) in the coordinates: placements and drifts at q_b = G q + o, Jacobians J_b G;
        (terms, definitions, pool) as :attr:`symdyn.result.Dynamics.operational`."""
        from .dynamics.temporaries import Temporaries

        subs = self.subs
        definitions = tuple((sym, d.xreplace(subs)) for sym, d in pool.definitions)
        new_pool = Temporaries.restored(definitions, prefix="_o")
        G = self.matrix()
        out = tuple(
            dataclasses.replace(
                t,
                placement=sp.ImmutableMatrix(sp.Matrix(t.placement).xreplace(subs)),
                jacobian=sp.ImmutableMatrix(sp.Matrix(t.jacobian).xreplace(subs) * G),
                drift=sp.ImmutableMatrix(sp.Matrix(t.drift).xreplace(subs)),
            )
            for t in terms
        )
        return out, definitions, new_pool

    def links_of(self, c: int) -> tuple[int, ...]:
        return tuple(i for i, (ci, _, _) in enumerate(self.per_link) if ci == c)

    def forces(self, v) -> sp.Matrix:
        """Gᵀ v: the coordinates' share of the links' forces."""
        out = [sp.S.Zero] * self.nv
        for i, (c, k, _) in enumerate(self.per_link):
            out[c] += k * v[i]
        return sp.Matrix(out)

    def congruent(self, M) -> sp.Matrix:
        """Gᵀ M G."""
        out = sp.zeros(self.nv, self.nv)
        M = sp.Matrix(M)
        for i, (ci, ki, _) in enumerate(self.per_link):
            for j, (cj, kj, _) in enumerate(self.per_link):
                if M[i, j] != 0:
                    out[ci, cj] += ki * kj * M[i, j]
        return out


def _coefficients(coupling: Coupling, B, C) -> tuple[sp.Matrix, sp.Matrix]:
    """(B, C) of the coordinates from the links' (module docstring), rows projected by Gᵀ."""
    nb, nv = len(coupling.per_link), coupling.nv
    pairs_b = S.velocity_pairs(nb)
    pairs = {p: k for k, p in enumerate(S.velocity_pairs(nv))}
    Bc = sp.zeros(nb, len(pairs))
    Cc = sp.zeros(nb, nv)
    B, C = sp.Matrix(B), sp.Matrix(C)
    for j, (c, k, _) in enumerate(coupling.per_link):
        Cc[:, c] += k * k * C[:, j]
    for col, (i, j) in enumerate(pairs_b):
        (ci, ki, _), (cj, kj, _) = coupling.per_link[i], coupling.per_link[j]
        if ci == cj:
            Cc[:, ci] += ki * kj * B[:, col]
        else:
            Bc[:, pairs[(min(ci, cj), max(ci, cj))]] += ki * kj * B[:, col]
    G = coupling.matrix()
    return G.T * Bc, G.T * Cc


def coupled(body: Dynamics, robot: Robot) -> Dynamics:
    """The dynamics of ``robot`` (with mimic joints) in its coordinates, from ``body``: the
    dynamics of :meth:`~symdyn.model.Robot.body_robot` (module docstring)."""
    from .dynamics.temporaries import Temporaries
    from .kinematics.jacobian import task_jacobian

    coupling = Coupling(robot.coupling(), robot.dof)
    subs = coupling.subs
    q, qd, qdd = S.joint_symbols(robot.dof)
    definitions = tuple((sym, d.xreplace(subs)) for sym, d in body.temporaries)
    pool = Temporaries.restored(definitions, prefix="_m")
    raw = body.working.raw

    def put(m):
        return sp.Matrix(m).xreplace(subs)

    B, C = _coefficients(coupling, put(raw.B), put(raw.C))
    terms = {
        "rigid_tau": coupling.forces(put(raw.rigid_tau)),
        "vg": coupling.forces(put(raw.vg)),
        "M": coupling.congruent(put(raw.M)),
        "V": coupling.forces(put(raw.V)),
        "G": coupling.forces(put(raw.G)),
        "F": coupling.forces(put(raw.F)),
        "B": B,
        "C": C,
        "wrench": coupling.forces(put(raw.wrench)),
        "Cm": coupling.congruent(put(raw.Cm)),
    }
    k, u = (sp.sympify(e).xreplace(subs) for e in body.working.energies)
    jac = jdot = None
    mode = None
    if robot.task is not None:  # the task Jacobian of the links' chain, in the coordinates: J_b G
        J = task_jacobian(body.chain, robot.task.frame, robot.task.components).xreplace(subs) * coupling.matrix()
        Jdot = sp.zeros(*J.shape)
        for i in range(robot.dof):
            Jdot += J.diff(q[i]) * qd[i]
        jac, jdot = sp.ImmutableMatrix(J), sp.ImmutableMatrix(Jdot * sp.Matrix(qd))
        mode = "composed"
    internal = WorkingTerms(
        raw=RawTerms.of(**terms),
        energies=(k, u),
        jacobian=jac,
        jdot_qd=jdot,
        transforms=tuple(sp.ImmutableMatrix(put(T)) for T in body.working.transforms),
        cartesian_terms=None,
        folded=body.working.folded,
        expand=pool.full if definitions else (lambda e: e),
        tidy=body.working.tidy,
        coupling=coupling,
        links=body,
    )
    return Dynamics(
        robot=robot,
        method=body.method,
        chain=body.chain,
        q=q,
        qd=qd,
        qdd=qdd,
        temporaries=definitions,
        cartesian=mode,
        working=internal,
        stage_seconds=body.stage_seconds,
    )
