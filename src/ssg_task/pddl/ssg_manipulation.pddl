; Multi-arm manipulation, classical (STRIPS with types): arms on fixed or mobile bases
; pick items from locations (table surfaces, containers), hand them to one another where
; their workspaces meet (an edge of the D-SSG), and place them; a mobile base drives
; between named base poses. The ssg_task knowledge base writes the problems.
;
; Types: an item is a thing to be moved (not "object": that is PDDL's root type); a
; location is where items stand (a spot on a table, a bag); a basepose is a named pose of
; one robot's base (a fixed robot has one).
(define (domain ssg_manipulation)
  (:requirements :strips :typing)
  (:types robot arm item location basepose)
  (:predicates
    (pose_of ?b - basepose ?r - robot)          ; b is a pose of r's base (static)
    (mobile ?r - robot)                         ; r's base can drive (static)
    (base_at ?b - basepose)                     ; the base of b's robot is at b
    (free ?a - arm)                             ; a's gripper holds nothing and a is idle
    (holding ?a - arm ?i - item)
    (in ?i - item ?l - location)                ; i stands at (on, in) l
    (reaches ?a - arm ?l - location ?b - basepose)            ; a can pick and place at l with its base at b
    (can_handover ?g - arm ?bg - basepose ?t - arm ?bt - basepose))  ; g, at bg, can hand to t, at bt
  (:action pick
    :parameters (?a - arm ?b - basepose ?i - item ?l - location)
    :precondition (and (free ?a) (in ?i ?l) (reaches ?a ?l ?b) (base_at ?b))
    :effect (and (not (free ?a)) (not (in ?i ?l)) (holding ?a ?i)))
  (:action place
    :parameters (?a - arm ?b - basepose ?i - item ?l - location)
    :precondition (and (holding ?a ?i) (reaches ?a ?l ?b) (base_at ?b))
    :effect (and (not (holding ?a ?i)) (in ?i ?l) (free ?a)))
  (:action handover
    :parameters (?g - arm ?bg - basepose ?t - arm ?bt - basepose ?i - item)
    :precondition (and (holding ?g ?i) (free ?t) (can_handover ?g ?bg ?t ?bt) (base_at ?bg) (base_at ?bt))
    :effect (and (not (holding ?g ?i)) (free ?g) (not (free ?t)) (holding ?t ?i)))
  (:action move_base
    :parameters (?r - robot ?from - basepose ?to - basepose)
    :precondition (and (mobile ?r) (pose_of ?from ?r) (pose_of ?to ?r) (base_at ?from))
    :effect (and (not (base_at ?from)) (base_at ?to))))
