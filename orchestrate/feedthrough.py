"""Direct feedthrough: which outputs follow which inputs at the same instant, and the loops they close.

An FMU's ModelStructure lists, for each output, the inputs it depends on
directly (``VariableInfo.dependencies``); an output without that list may
depend on every input.  A cycle of such dependencies across connections is an
*algebraic loop*: its values at one instant depend on themselves.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from .fmu import VariableInfo


def direct_inputs(output: VariableInfo, inputs: Iterable[str]) -> list[str]:
    """The inputs among ``inputs`` that ``output`` depends on directly.

    Parameters
    ----------
    output : VariableInfo
        An output variable.
    inputs : iterable of str
        Input names of the same instance (the connected ones).

    Returns
    -------
    list of str
        All of ``inputs`` when the FMU does not state the output's dependencies.
    """
    if output.dependencies is None:
        return list(inputs)
    return [name for name in inputs if name in output.dependencies]


def cycles(nodes: list[str], edges: list[tuple[str, str]]) -> list[list[str]]:
    """The strongly connected groups of more than one node of a directed graph.

    Parameters
    ----------
    nodes : list of str
        Node names; each group lists its nodes in this order.
    edges : list of (str, str)
        Directed edges (from, to) between nodes.
    """
    if not nodes or not edges:
        return []
    # scipy.sparse costs a quarter of a second to import: paid by the runs that need it,
    # not by every command that imports the engine (orchestrate list, --help)
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    index = {n: k for k, n in enumerate(nodes)}
    rows = [index[a] for a, _ in edges]
    columns = [index[b] for _, b in edges]
    graph = coo_matrix((np.ones(len(edges)), (rows, columns)), shape=(len(nodes), len(nodes)))
    _, labels = connected_components(graph, directed=True, connection="strong")
    groups: dict[int, list[str]] = {}
    for node, label in zip(nodes, labels):
        groups.setdefault(int(label), []).append(node)
    return [group for group in groups.values() if len(group) > 1]


def _one_cycle(group: list[str], edges: list[tuple[str, str]]) -> list[str]:
    """A closed path through ``group`` that starts and ends at its first node."""
    members = set(group)
    successors: dict[str, list[str]] = {}
    for a, b in edges:
        if a in members and b in members:
            successors.setdefault(a, []).append(b)
    start = group[0]
    path, seen = [start], {start}
    stack = [iter(successors.get(start, []))]
    while stack:
        for node in stack[-1]:
            if node == start:
                return path + [start]
            if node not in seen:
                seen.add(node)
                path.append(node)
                stack.append(iter(successors.get(node, [])))
                break
        else:
            stack.pop()
            path.pop()
    return group + [start]  # not reached: a strongly connected group holds a cycle through each node


def algebraic_loops(variables: Mapping[str, Mapping[str, VariableInfo]],
                    connections: Iterable[tuple[str, str, str, str]]) -> list[list[str]]:
    """Every algebraic loop of a coupled system, each as a closed path of ``instance.variable``.

    Parameters
    ----------
    variables : mapping
        The variables of each instance's FMU, by instance name.
    connections : iterable of tuple
        (source instance, source variable, sink instance, sink variable).

    Returns
    -------
    list of list of str
        Each loop starts at an output and ends there again, e.g.
        ``["a.y", "b.u", "b.y", "a.u", "a.y"]``; empty when there is none.
    """
    connections = list(connections)
    edges, nodes = [], []
    fed: dict[str, list[str]] = {}
    for src, src_var, dst, dst_var in connections:
        edges.append((f"{src}.{src_var}", f"{dst}.{dst_var}"))
        fed.setdefault(dst, []).append(dst_var)
        nodes.extend(edges[-1])
    for instance, output in {(src, src_var) for src, src_var, _, _ in connections}:
        for name in direct_inputs(variables[instance][output], fed.get(instance, [])):
            edges.append((f"{instance}.{name}", f"{instance}.{output}"))
    nodes = list(dict.fromkeys(nodes))
    outputs = {f"{src}.{src_var}" for src, src_var, _, _ in connections}
    loops = []
    for group in cycles(nodes, edges):
        group.sort(key=lambda node: node not in outputs)  # stable: start at an output
        loops.append(_one_cycle(group, edges))
    return loops


def describe(loop: list[str]) -> str:
    """A loop as text: ``a.y -> b.u -> b.y -> a.u -> a.y``."""
    return " -> ".join(loop)
