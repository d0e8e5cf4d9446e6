task: cleaning_up_the_kitchen_only
description: >-
  Switch the sink on and open the cabinets and the refrigerator; drop the rag into the sink (it soaks); put the
  stained plate on top of the soaked rag (it is scrubbed clean), then into a cabinet; the oil into the other
  cabinet; the broom into a cabinet that is still dusty; the soap on a free floor cell next to the sink; the
  blender on top of the countertop (nearest first throughout).
provenance: >-
  The pick/place, toggle and open nodes of the ABIL tasks (trainval-put-abil-bc.py, cleaning_a_car's soaked rag);
  the paper has no CleaningUpTheKitchenOnly task. The route is the one of the reference study (section 5).
predicates:
  - (handsfree)
  - (toggled_on ?s - sink)
  - (open ?c - cabinet electric_refrigerator)
  - (inhand ?x - rag plate vegetable_oil broom soap blender)
  - (inside ?r - rag ?s - sink)
  - (nextto ?r - rag soap ?s - sink)
  - (inside ?x - plate vegetable_oil ?c - cabinet)
  - (inside ?x - casserole apple ?f - electric_refrigerator)
  - (stained ?p - plate)
  - (dusty ?c - cabinet)
  - (ontop ?b - blender ?t - countertop)
nodes:
  done: >-
    (and (forall (?b - blender) (exists (?t - countertop) (ontop ?b ?t)))
         (forall (?x - soap) (exists (?s - sink) (nextto ?x ?s)))
         (exists (?c - cabinet) (and (inside vegetable_oil_0 ?c) (not (inside plate_0 ?c))))
         (exists (?c - cabinet) (and (inside plate_0 ?c) (not (inside vegetable_oil_0 ?c))))
         (forall (?c - cabinet) (not (dusty ?c)))
         (forall (?p - plate) (not (stained ?p)))
         (forall (?r - rag) (exists (?s - sink) (or (inside ?r ?s) (nextto ?r ?s))))
         (forall (?x - casserole apple) (exists (?f - electric_refrigerator) (inside ?x ?f))))
  carry_rag: (exists (?r - rag) (inhand ?r))
  carry_plate: (exists (?p - plate) (inhand ?p))
  carry_oil: (exists (?o - vegetable_oil) (inhand ?o))
  carry_broom: (exists (?b - broom) (inhand ?b))
  carry_soap: (exists (?x - soap) (inhand ?x))
  carry_blender: (exists (?b - blender) (inhand ?b))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: free
    to: free
    operator: toggle_on
    args: (?s - sink)
  - from: free
    to: free
    operator: open
    args: (?c - cabinet electric_refrigerator)
  - from: free
    to: carry_rag
    operator: pick
    args: (?r - rag)
    if: (and (exists (?s - sink) (toggled_on ?s)) (not (exists (?s - sink) (inside ?r ?s))))
  - from: carry_rag
    to: free
    operator: place_in
    args: (?r - rag ?s - sink)
    if: (toggled_on ?s)
    description: the switched-on sink soaks the rag
  - from: free
    to: carry_plate
    operator: pick
    args: (?p - plate)
    if: >-
      (and (exists (?r - rag) (exists (?s - sink) (inside ?r ?s))) (not (exists (?c - cabinet) (inside ?p ?c))))
  - from: carry_plate
    to: free
    operator: place_on
    args: (?p - plate ?r - rag)
    if: (and (stained ?p) (exists (?s - sink) (inside ?r ?s)))
    del: (stained ?p)
    description: on top of the soaked rag in the sink, which scrubs it
  - from: carry_plate
    to: [free, done]
    operator: place_in
    args: (?p - plate ?c - cabinet)
    if: (and (not (stained ?p)) (open ?c) (not (exists (?o - vegetable_oil) (inside ?o ?c))))
  - from: free
    to: carry_oil
    operator: pick
    args: (?o - vegetable_oil)
    if: (not (exists (?c - cabinet) (inside ?o ?c)))
  - from: carry_oil
    to: [free, done]
    operator: place_in
    args: (?o - vegetable_oil ?c - cabinet)
    if: (and (open ?c) (not (exists (?p - plate) (inside ?p ?c))))
  - from: free
    to: carry_broom
    operator: pick
    args: (?b - broom)
    if: (exists (?c - cabinet) (dusty ?c))
  - from: carry_broom
    to: [free, done]
    operator: place_in
    args: (?b - broom ?c - cabinet)
    if: (and (open ?c) (dusty ?c))
    del: (dusty ?c)
    description: a cleaner at the same location removes the dust
  - from: free
    to: carry_soap
    operator: pick
    args: (?x - soap)
    if: (not (exists (?s - sink) (nextto ?x ?s)))
  - from: carry_soap
    to: [free, done]
    operator: place_next_to
    args: (?x - soap ?s - sink)
  - from: free
    to: carry_blender
    operator: pick
    args: (?b - blender)
    if: (not (exists (?t - countertop) (ontop ?b ?t)))
  - from: carry_blender
    to: [free, done]
    operator: place_on
    args: (?b - blender ?t - countertop)
  - from: carry_rag
    to: carry_rag
    operator: toggle_on
    args: (?s - sink)
    description: order-free alternatives, switching or opening while carrying
  - from: carry_plate
    to: carry_plate
    operator: open
    args: (?c - cabinet)
  - from: carry_oil
    to: carry_oil
    operator: open
    args: (?c - cabinet)
  - from: carry_broom
    to: carry_broom
    operator: open
    args: (?c - cabinet)
