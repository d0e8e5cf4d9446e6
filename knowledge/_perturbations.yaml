# Knowledge-base perturbations: named, seeded ways to make a knowledge base wrong (the kb_robustness split).
#
# Each kind names one generic operation (minibehavior_abil/spec/perturb/operations.py) and its parameters; the code
# that applies it knows nothing about any task. A perturbation is written KIND:SEVERITY:SEED, e.g.
# drop_edge:2:0: SEVERITY operations of the kind, drawn deterministically from SEED. Every operation is
# applied to the KB file's data, and the result is validated like any knowledge file (parsed, grounded on every
# variant); a draw that makes it invalid, or that grounds to the same FSM as before (no effective change), is
# redrawn and its reason recorded. Add a kind by adding an entry
# here: `abil-bench check-knowledge TASK --perturb KIND` shows what it does. Format: docs/knowledge_robustness.md.
#
# operations (params):
#   drop_edge              remove one edge. select: optional_or_order_free (an edge that shares its from node
#                          with another edge: an optional step or one of several orders) or any.
#   drop_condition_atom    remove one atom occurrence from a condition (the knowledge says less).
#                          conditions: any, nodes (non-accepting node conditions; one left empty is "true")
#                          or guards (edge `if` guards; one left empty is dropped).
#   add_precondition       conjoin one atom of a tracked template to an edge's `if` guard (the knowledge
#                          says something false). polarity: positive, negative or either; the atom's
#                          variables are the edge's where the categories agree, else existentially quantified.
#   swap_edges             swap the order of two sub-goals. among: consecutive (an edge into a node and an
#                          edge out of it exchange operator, arguments, guard and effects: do the second
#                          first), same_source (two edges leaving one node exchange their priority: the
#                          agent pursues the other alternative first) or any (both kinds of pair).
#   retype_argument        give one edge argument another category of the same argument type (item or
#                          furniture; BabyAI: item, door or token) that the task has, so the operator binds
#                          the wrong kind of object.
max_draws: 40          # draws tried per operation before the perturbation is declared impossible for a KB
kinds:
  drop_edge:
    description: drop an optional or order-free edge (the knowledge misses a way to proceed)
    operation: drop_edge
    params: {select: optional_or_order_free}
  drop_condition_atom:
    description: drop one atom from a node condition or an edge guard (the knowledge says less)
    operation: drop_condition_atom
    params: {conditions: any}
  spurious_precondition:
    description: add a precondition to an edge (the knowledge says something false)
    operation: add_precondition
    params: {polarity: either}
  swap_subgoals:
    description: swap the order of two sub-goals (consecutive steps, or the priority of two alternatives)
    operation: swap_edges
    params: {among: any}
  rename_argument_type:
    description: rename an operator argument's type so it binds the wrong kind of object
    operation: retype_argument
    params: {}
