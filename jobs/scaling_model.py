#!/usr/bin/python3
"""Strong-scaling model of a winglbm run: per-rank bytes exchanged and time per fine step for
1 ... 4096 ranks, given a network's bandwidth and latency and a per-rank compute rate.

    jobs/scaling_model.py [CONFIG.toml] [--ranks 1,2,4,...] [--bandwidth-gbps 100]
                          [--latency-us 1.5] [--mlups-per-rank R] [--ranks-per-node 1]
                          [--comm-limit 0.2] [--precision double|float] [--binary WINGLBM]

Sizes come from `winglbm check --json --ranks N` for every N (the levels' nodes, faces, rank
grids and most loaded rank: the decomposition the code itself would choose, not a copy of
its rule). The default CONFIG is inputs/revolving_re1000_a45.toml, the paper's Re = 1000 case
(a 720 x 721 x 721 coarse level and a 361^3 fine block). The compute rate is check's per-rank
rate (`assumed_mlups_per_rank`: `winglbm bench --calibrate`'s two-level rate when a
calibration file holds one, else check's assumed 15) unless --mlups-per-rank is given.

What one fine step moves, for the busiest rank (one inside the rank grid):
- halo (parallel/population_halo.hpp): after each sweep, to each of up to 26 neighbours, the
  populations whose velocity points into the neighbour's region and only the ghost nodes an
  owned node streamed into. D3Q15 on a box nx x ny x nz, across the +x face:
  ny nz (c = e_x) + 4 (ny - 1)(nz - 1) (the four c = (1, +-1, +-1)); across an x-y edge
  2 (nz - 1); across a corner 1 value. No message across a wall or the block's interface,
  none to itself (one rank along a periodic axis). The fine level exchanges once per fine
  step, the coarse level once per coarse step (half a time per fine step).
- interface (refinement/coarse_to_fine.hpp, fine_to_coarse.hpp), once per coarse step, for a
  rank holding a corner of the fine block (the busiest on the interface): per block face it
  touches, the coarse stencil of its patch of the interface layer, (n_b/2 + 3)(n_c/2 + 3)
  coarse nodes of 15 populations (cubic Lagrange, 4 coarse nodes per axis), and the
  restriction of the coarse border layer, (n_b/2)(n_c/2) nodes of 15 populations; all of it
  counted as crossing the network (an upper bound: the two levels' rank grids differ, so most
  of it does).
- immersed boundary (ib/multi_direct_forcing.hpp), per fine step: the forcing of the points on
  the busiest rank, which does not shrink once the wings' ranks hold few points each (the
  points lie on the ranks the wings cross), and its allreduces over all ranks: of the shared
  points' 3 velocities in each of its passes but the last, of all 3 N in the last (see
  ib_seconds);
- time: compute = the busiest rank's lattice updates per fine step (coarse nodes / 2 + fine
  nodes) / rate; communication = messages x latency + the bytes that leave the node /
  (bandwidth / ranks per node). With R ranks per node taken as a cube of the rank grid, the
  share of a rank's bytes on the node's surface is R^(-1/3); the rest moves through shared
  memory, counted for its latency only. The step is
  compute + communication today (the exchange follows the sweep); 'overlapped' is
  max(compute, communication), the bound an exchange hidden behind the interior sweep
  reaches (issue 15, target 4).

The table ends with the rank count from which communication exceeds --comm-limit of the
step (no overlap): where strong scaling stops paying.
"""

import argparse
import json
import math
import os
import pathlib
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_CONFIG = REPO / "inputs" / "revolving_re1000_a45.toml"
Q = 15
POPULATIONS_PER_FACE = 5  # D3Q15 velocities with c . n = 1 across a face


def sides(dims, faces):
    """The sides (-1, +1) of each axis on which the busiest rank (one inside the rank grid) has
    a neighbour on another rank: both when the axis has 3 or more ranks, or 2 on a periodic
    axis; one side with 2 ranks between walls or interfaces; none with 1 rank."""
    out = []
    for d, (lo, hi) in zip(dims, faces):
        periodic = lo == "periodic" and hi == "periodic"
        if d == 1:
            out.append(())
        elif d >= 3 or periodic:
            out.append((-1, 1))
        else:
            out.append((1,))
    return out


def halo_exchange(box, axis_sides):
    """(values, messages) one halo exchange sends from a rank of `box` nodes, neighbours on
    the given sides of each axis (D3Q15, parallel/population_halo.hpp)."""
    values = messages = 0
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                d = (dx, dy, dz)
                nonzero = [a for a in range(3) if d[a] != 0]
                if not nonzero or any(d[a] not in axis_sides[a] for a in nonzero):
                    continue
                along = [box[a] for a in range(3) if d[a] == 0]
                if len(nonzero) == 1:  # face: e_a on all its nodes, 4 diagonals off its rim
                    n_b, n_c = along
                    values += n_b * n_c + 4 * (n_b - 1) * (n_c - 1)
                elif len(nonzero) == 2:  # edge: the 2 diagonals along it
                    values += 2 * (along[0] - 1)
                else:  # corner: one diagonal, one node
                    values += 1
                messages += 1
    return values, messages


def box_of(level):
    """The largest box of a level's split (ceil of nodes over ranks per axis)."""
    return [math.ceil(n / d) for n, d in zip(level["nodes"], level["rank_grid"])]


def interface_exchange(fine_box, fine_dims):
    """(values, messages) per coarse step for the fine rank on a corner of the block: on each
    block face it touches, the coarse stencil of its interface patch (coarse to fine) and the
    restriction of the coarse border layer under it (fine to coarse), 15 populations a node."""
    values = messages = 0
    for a in range(3):
        faces_touched = 2 if fine_dims[a] == 1 else 1
        n_b, n_c = [fine_box[b] for b in range(3) if b != a]
        stencil = (n_b // 2 + 3) * (n_c // 2 + 3)
        border = (n_b // 2) * (n_c // 2)
        values += faces_touched * Q * (stencil + border)
        messages += faces_touched * 2 * 4  # about 4 coarse owners of a patch, each way
    return values, messages


def network_share(ranks_per_node, ranks):
    """The share of a rank's bytes that leaves its node: the node's ranks taken as a cube of
    the rank grid, only the faces on the node's surface, R^(-1/3) of them, cross the network;
    1 with one rank per node. All ranks on one node (ranks <= R) keep the same bound, though
    none of their bytes leaves it."""
    r = min(ranks_per_node, ranks)
    return r ** (-1 / 3)


def allreduce_seconds(ranks, nbytes, latency_s, bandwidth_bytes_s):
    """A large-message allreduce (reduce-scatter + allgather): 2 log2(P) latencies and
    2 (P - 1) / P of the bytes through each rank's link; 0 on one rank."""
    if ranks == 1:
        return 0.0
    return 2 * math.log2(ranks) * latency_s + 2 * (ranks - 1) / ranks * nbytes / bandwidth_bytes_s


def ib_seconds(plan, us_per_point, latency_s, bandwidth_bytes_s, ranks_per_node=1):
    """(compute, communication) seconds of the immersed boundary per fine step: its points'
    forcing on the busiest rank, the points shared by the fine ranks one L x L wing crosses
    (2 ceil(L / b)^2 of them for the two wings, b the fine boxes' mean side: the wings lie
    across the block's middle), at us_per_point (for 5 iterations, scaled by
    (iterations + 1) / 6); and its collectives over all ranks (multi_direct_forcing.hpp): the
    initial interpolation and each iteration's reduce the 3 velocities of the shared points,
    those whose 4-node support crosses a cut of the fine rank grid (a fraction
    1 - prod_a (1 - 3 / b_a) over the split axes, b_a the boxes' side: a support spans 3 of a
    box's b_a node gaps), the final interpolation all 3 N with the force and the power;
    taken as hierarchical: reduced on each node through memory (its log2 R latencies), then
    over the nodes at the node's full bandwidth."""
    points = plan.get("ib_points", 0)
    if not points:
        return 0.0, 0.0
    passes = plan.get("ib_iterations", 5) + 1
    fine = plan["levels"][-1]
    b = sum(n / d for n, d in zip(fine["nodes"], fine["rank_grid"])) / 3
    holders = min(math.prod(fine["rank_grid"]), 2 * math.ceil(plan["L_cells"] / b) ** 2)
    compute = us_per_point * 1e-6 * passes / 6 * points / holders
    unshared = 1.0
    for n, d in zip(fine["nodes"], fine["rank_grid"]):
        if d > 1:
            unshared *= max(0.0, 1.0 - 3.0 / (n / d))
    shared = points * (1.0 - unshared)
    r = min(ranks_per_node, plan["ranks"])
    nodes = math.ceil(plan["ranks"] / r)

    def allreduce(nbytes):
        return (2 * math.log2(r) * latency_s +
                allreduce_seconds(nodes, nbytes, latency_s, bandwidth_bytes_s))

    comm = passes * allreduce(3 * shared * 8) + allreduce((3 * points + 4) * 8)
    return compute, comm


def model_row(plan, rate_mlups, bandwidth_bytes_s, latency_s, ranks_per_node, value_bytes,
              ib_us_per_point=0.0):
    """One rank count's row: bytes and messages per fine step of the busiest rank, its compute
    and communication time per fine step (the immersed boundary's apart)."""
    levels = {level["name"]: level for level in plan["levels"]}
    two_level = plan["two_level"]
    bytes_halo = messages = 0.0
    updates = 0.0
    for name, level in levels.items():
        per_fine_step = 0.5 if (two_level and name == "coarse") else 1.0
        values, n = halo_exchange(box_of(level), sides(level["rank_grid"], level["faces"]))
        bytes_halo += per_fine_step * values * value_bytes
        messages += per_fine_step * n
        updates += per_fine_step * level["max_nodes_per_rank"]
    bytes_interface = 0.0
    if two_level and plan["ranks"] > 1:
        fine = levels["fine"]
        values, n = interface_exchange(box_of(fine), fine["rank_grid"])
        bytes_interface = 0.5 * values * value_bytes
        messages += 0.5 * n
    link = bandwidth_bytes_s / min(ranks_per_node, plan["ranks"])
    compute = updates / (rate_mlups * 1e6)
    comm = messages * latency_s + (bytes_halo + bytes_interface) * network_share(
        ranks_per_node, plan["ranks"]) / link
    ib_compute, ib_comm = ib_seconds(plan, ib_us_per_point, latency_s, bandwidth_bytes_s,
                                     ranks_per_node)
    return {"ranks": plan["ranks"], "ib_points": plan.get("ib_points", 0), "grids": [lv["rank_grid"] for lv in plan["levels"]],
            "mib_per_rank": plan["mib_per_rank"], "updates": updates,
            "bytes_halo": bytes_halo, "bytes_interface": bytes_interface, "messages": messages,
            "compute_s": compute, "comm_s": comm, "ib_compute_s": ib_compute,
            "ib_comm_s": ib_comm, "step_s": compute + comm + ib_compute + ib_comm,
            "overlapped_s": max(compute, comm) + ib_compute + ib_comm}


def check_plan(binary, config, ranks, sets):
    cmd = [str(binary), "check", str(config), "--json", "--ranks", str(ranks)]
    for s in sets:
        cmd += ["--set", s]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        return None, (proc.stdout + proc.stderr).strip()
    return json.loads(proc.stdout), ""


def table(rows, limit):
    """The table as text (the same rows docs/performance.md shows)."""
    one = rows[0]
    head = (f"{'ranks':>6} {'coarse grid':>11} {'fine grid':>10} {'MiB/rank':>9} "
            f"{'halo KB':>9} {'iface KB':>9} {'msgs':>6} {'compute ms':>11} {'comm ms':>9} "
            f"{'ib ms':>7} {'step ms':>9} {'comm %':>7} {'eff %':>6} {'overlap ms':>11}")
    lines = [head]
    stop = None
    for r in rows:
        grids = ["x".join(map(str, g)) for g in r["grids"]]
        coarse, fine = (grids + grids)[:2] if len(grids) == 1 else grids
        share = (r["comm_s"] + r["ib_comm_s"]) / r["step_s"]
        efficiency = one["step_s"] * one["ranks"] / (r["step_s"] * r["ranks"])
        if stop is None and share > limit:
            stop = r["ranks"]
        lines.append(
            f"{r['ranks']:>6} {coarse:>11} {fine:>10} {r['mib_per_rank']:>9.0f} "
            f"{r['bytes_halo'] / 1e3:>9.1f} {r['bytes_interface'] / 1e3:>9.1f} "
            f"{r['messages']:>6.0f} {r['compute_s'] * 1e3:>11.3f} {r['comm_s'] * 1e3:>9.3f} "
            f"{(r['ib_compute_s'] + r['ib_comm_s']) * 1e3:>7.3f} "
            f"{r['step_s'] * 1e3:>9.3f} {100 * share:>7.1f} {100 * efficiency:>6.1f} "
            f"{r['overlapped_s'] * 1e3:>11.3f}")
    if stop is None:
        lines.append(f"communication stays below {100 * limit:.0f} % of the step up to "
                     f"{rows[-1]['ranks']} ranks")
    else:
        lines.append(f"communication exceeds {100 * limit:.0f} % of the step (no overlap) "
                     f"from {stop} ranks on")
    return "\n".join(lines), stop


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("config", nargs="?", default=str(DEFAULT_CONFIG))
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--ranks", default=",".join(str(2 ** k) for k in range(13)),
                   help="rank counts, comma-separated (default 1,2,4,...,4096)")
    p.add_argument("--bandwidth-gbps", type=float, default=100.0, help="per node, Gbit/s")
    p.add_argument("--latency-us", type=float, default=1.5, help="per message, microseconds")
    p.add_argument("--mlups-per-rank", type=float,
                   help="compute rate (default: winglbm check's assumed_mlups_per_rank)")
    p.add_argument("--ranks-per-node", type=int, default=1,
                   help="ranks sharing one node's network bandwidth")
    p.add_argument("--ib-us-per-point", type=float, default=3.75,
                   help="immersed boundary forcing, microseconds per point per fine step at 5 "
                   "iterations (bench --calibrate's ib_seconds_per_point; 0: leave it out)")
    p.add_argument("--comm-limit", type=float, default=0.2,
                   help="communication share of the step where scaling stops paying")
    p.add_argument("--json", action="store_true", help="the rows as JSON instead of the table")
    p.add_argument("--binary", help="winglbm executable (default $WINGLBM_BINARY, else "
                   "build/winglbm of this repository)")
    a = p.parse_args(argv)
    binary = pathlib.Path(a.binary or os.environ.get("WINGLBM_BINARY") or
                          REPO / "build" / "winglbm")
    rows, skipped = [], []
    rate = a.mlups_per_rank
    for n in (int(x) for x in a.ranks.split(",")):
        plan, error = check_plan(binary, a.config, n, a.set)
        if plan is None:
            skipped.append(f"{n} ranks: {error}")
            continue
        if rate is None:
            rate = plan["assumed_mlups_per_rank"]
            source = f"winglbm check: {plan.get('rate_source', 'assumed')}"
        value_bytes = 8 if plan["precision"] == "double" else 4
        rows.append(model_row(plan, rate, a.bandwidth_gbps * 1e9 / 8, a.latency_us * 1e-6,
                              a.ranks_per_node, value_bytes, a.ib_us_per_point))
    if not rows:
        print("\n".join(skipped), file=sys.stderr)
        return 2
    if a.json:
        print(json.dumps(rows, indent=1))
        return 0
    if a.mlups_per_rank:
        source = "given (--mlups-per-rank)"
    print(f"# {pathlib.Path(a.config).name}: {rows[0]['updates']:.4g} lattice updates per fine "
          f"step on 1 rank; {a.bandwidth_gbps:g} Gb/s per node shared by {a.ranks_per_node} "
          f"rank(s), {a.latency_us:g} us per message; {rate:.4g} MLUPS per rank ({source}); "
          f"immersed boundary {rows[0].get('ib_points', 0)} points at {a.ib_us_per_point:g} us")
    print("# per fine step, busiest rank: halo and interface kB sent, messages, times in ms "
          "(ib: forcing + its allreduces); comm % = (comm + the IB's allreduces) / step; eff = "
          "strong-scaling efficiency against 1 rank; overlap = max(compute, comm) + ib")
    text, _ = table(rows, a.comm_limit)
    print(text)
    for s in skipped:
        print(f"# skipped {s}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
