"""Runs exported trees in BehaviorTree.CPP 4 (through its Python bindings,
`behaviortreepy`) with scripted leaves, and prints what every tick did.

Reads one JSON object from stdin:

    {"cases": [{"xml": "<root ...>", "uses": [{"name": "c0", "args": []}, ...],
                "scripts": [{"lists": {"c0": "SFS", "near(3)": "F"}, "halt_after": 5}],
                "ticks": 24}]}

A case with `"load": true` is a whole exported program: it is only loaded, and its one
run is {"steps": []} or the error.

`uses` describes every leaf element of the document, in document order, as the leaf's
name and its arguments, each either written out or read from a port of the tree around
it (a tree parameter): {"name": "near", "args": [{"text": "3"}, {"port": "p"}]}. Ports
cannot be declared through the bindings, so each leaf element loses its port attributes
and is named after its place in `uses` (the `name` attribute, which BehaviorTree.CPP
passes to the callbacks); its call text, `near(3, 5)`, is made at each tick with the
value of `p` on the blackboard of its subtree, where the `<SubTree>` ports that use it
put the arguments (as text: the random trees pass integers, written as the call texts
write them). A leaf answers from the list of its call text, one status per tick of it,
the last one repeating; a halt does not move the list.

Prints one JSON object: {"results": [[run, ...] per case]}, where a run is
{"steps": [{"status": "S"|"F"|"R"|null, "ticked": [[text, "S"], ...], "halted": [text]}]}
or {"error": "what BehaviorTree.CPP said"}; a halt from outside is a step with status null.
"""

import json
import sys
import xml.etree.ElementTree as ET

import behaviortreepy as bt

# The elements the exporter writes that are not leaves.
STRUCTURE = {
    "root", "BehaviorTree", "TreeNodesModel", "Sequence", "ReactiveSequence",
    "Fallback", "ReactiveFallback", "Parallel", "Inverter", "ForceSuccess",
    "ForceFailure", "RetryUntilSuccessful", "Repeat", "SubTree", "Timeout", "Delay",
    "Assert", "Property",
}

LETTER = {
    bt.NodeStatus.SUCCESS: "S",
    bt.NodeStatus.FAILURE: "F",
    bt.NodeStatus.RUNNING: "R",
}
STATUS = {letter: status for status, letter in LETTER.items()}


def prepare(text, uses):
    """The document with each leaf named after its place in `uses` and without its
    ports, and the leaf IDs the model declares as conditions and as actions. The rest
    stays as exported, the model and what only the language has included."""
    root = ET.fromstring(text)
    conditions, actions = [], []
    model = root.find("TreeNodesModel")
    if model is not None:
        for decl in model:
            if decl.tag == "Condition":
                conditions.append(decl.get("ID"))
            elif decl.tag == "Action":
                actions.append(decl.get("ID"))
    leaves = [el for tree in root.findall("BehaviorTree") for el in tree.iter()
              if el.tag not in STRUCTURE]
    if len(leaves) != len(uses):
        raise ValueError(f"{len(leaves)} leaf elements, {len(uses)} call texts")
    for index, el in enumerate(leaves):
        el.attrib.clear()
        el.set("name", str(index))
    return ET.tostring(root, encoding="unicode"), conditions, actions


def call_text(node, uses):
    """The call text of the leaf `node` now: its arguments, with the ports of its
    subtree read from the blackboard."""
    use = uses[int(node.name())]
    if not use["args"]:
        return use["name"]
    blackboard = node.config().blackboard
    args = [arg["text"] if "text" in arg else blackboard.get_string(arg["port"])
            for arg in use["args"]]
    return f"{use['name']}({', '.join(args)})"


class Leaves:
    """The scripted leaves of one run, and the record of the current tick."""

    def __init__(self, lists, uses):
        self.lists = lists
        self.uses = uses
        self.positions = {key: 0 for key in lists}
        self.ticked = []
        self.halted = []

    def answer(self, node):
        text = call_text(node, self.uses)
        letters = self.lists[text]
        letter = letters[min(self.positions[text], len(letters) - 1)]
        self.positions[text] += 1
        self.ticked.append([text, letter])
        return STATUS[letter]

    def halt(self, node):
        self.halted.append(call_text(node, self.uses))

    def take(self, status):
        step = {"status": status, "ticked": self.ticked, "halted": self.halted}
        self.ticked, self.halted = [], []
        return step


def run(xml, uses, conditions, actions, script, ticks):
    leaves = Leaves(script["lists"], uses)
    factory = bt.BehaviorTreeFactory()
    for name in conditions:
        factory.register_simple_condition(name, leaves.answer)
    for name in actions:
        factory.register_simple_stateful_action(name, leaves.answer, leaves.answer, leaves.halt)
    tree = factory.create_tree_from_text(xml)
    steps = []
    for tick in range(1, ticks + 1):
        status = tree.tick_exactly_once()
        steps.append(leaves.take(LETTER[status]))
        if script.get("halt_after") == tick:
            tree.halt_tree()
            steps.append(leaves.take(None))
    return {"steps": steps}


def load(xml, conditions, actions):
    """Loads the document into BehaviorTree.CPP, every leaf registered, and makes an
    instance of each of its trees."""
    factory = bt.BehaviorTreeFactory()
    for name in conditions:
        factory.register_simple_condition(name, lambda node: bt.NodeStatus.SUCCESS)
    for name in actions:
        factory.register_simple_action(name, lambda node: bt.NodeStatus.SUCCESS)
    factory.register_behavior_tree_from_text(xml)
    trees = factory.registered_behavior_trees()
    if not trees:
        raise ValueError("no tree registered")
    for tree in trees:
        factory.create_tree(tree)


def main():
    request = json.load(sys.stdin)
    results = []
    for case in request["cases"]:
        runs = []
        try:
            xml, conditions, actions = prepare(case["xml"], case["uses"])
        except Exception as error:  # reported per run, like a tree that does not load
            runs = [{"error": f"prepare: {error}"} for _ in case["scripts"]]
            results.append(runs)
            continue
        if case.get("load"):
            # A whole exported program: loaded, not ticked (its timing nodes would run
            # on the wall clock there).
            try:
                load(xml, conditions, actions)
                runs.append({"steps": []})
            except Exception as error:
                runs.append({"error": str(error)})
        for script in case["scripts"]:
            try:
                runs.append(run(xml, case["uses"], conditions, actions, script, case["ticks"]))
            except Exception as error:
                runs.append({"error": str(error)})
        results.append(runs)
    json.dump({"results": results}, sys.stdout)


if __name__ == "__main__":
    main()
