; Multi-arm manipulation, PDDL 2.1 durative actions: the classical domain
; (ssg_manipulation.pddl) with each action's duration from the motion layer's estimate
; (the knowledge base's functions, in seconds), so that a temporal planner runs the arms
; of several robots at the same time. An arm is busy (not free) for the whole of its
; action, and a base holds still while its arms pick, place or hand over (at its start
; and over all of it: PDDL 2.1's over all leaves the start out).
(define (domain ssg_manipulation_temporal)
  (:requirements :strips :typing :durative-actions :numeric-fluents)
  (:types robot arm item location basepose)
  (:predicates
    (pose_of ?b - basepose ?r - robot)
    (mobile ?r - robot)
    (base_at ?b - basepose)
    (free ?a - arm)
    (holding ?a - arm ?i - item)
    (in ?i - item ?l - location)
    (reaches ?a - arm ?l - location ?b - basepose)
    (can_handover ?g - arm ?bg - basepose ?t - arm ?bt - basepose))
  (:functions
    (pick_time ?a - arm ?l - location)                      ; [s]
    (place_time ?a - arm ?l - location)                     ; [s]
    (handover_time ?g - arm ?t - arm)                       ; [s]
    (move_time ?r - robot ?from - basepose ?to - basepose)) ; [s]
  (:durative-action pick
    :parameters (?a - arm ?b - basepose ?i - item ?l - location)
    :duration (= ?duration (pick_time ?a ?l))
    :condition (and (at start (free ?a)) (at start (in ?i ?l)) (at start (reaches ?a ?l ?b))
                    (at start (base_at ?b)) (over all (base_at ?b)))
    :effect (and (at start (not (free ?a))) (at start (not (in ?i ?l))) (at end (holding ?a ?i))))
  (:durative-action place
    :parameters (?a - arm ?b - basepose ?i - item ?l - location)
    :duration (= ?duration (place_time ?a ?l))
    :condition (and (at start (holding ?a ?i)) (at start (reaches ?a ?l ?b))
                    (at start (base_at ?b)) (over all (base_at ?b)))
    :effect (and (at start (not (holding ?a ?i))) (at end (in ?i ?l)) (at end (free ?a))))
  (:durative-action handover
    :parameters (?g - arm ?bg - basepose ?t - arm ?bt - basepose ?i - item)
    :duration (= ?duration (handover_time ?g ?t))
    :condition (and (at start (free ?t)) (over all (holding ?g ?i)) (at start (can_handover ?g ?bg ?t ?bt))
                    (at start (base_at ?bg)) (at start (base_at ?bt)) (over all (base_at ?bg))
                    (over all (base_at ?bt)))
    :effect (and (at start (not (free ?t))) (at end (not (holding ?g ?i))) (at end (free ?g))
                 (at end (holding ?t ?i))))
  (:durative-action move_base
    :parameters (?r - robot ?from - basepose ?to - basepose)
    :duration (= ?duration (move_time ?r ?from ?to))
    :condition (and (at start (mobile ?r)) (at start (pose_of ?from ?r)) (at start (pose_of ?to ?r))
                    (at start (base_at ?from)))
    :effect (and (at start (not (base_at ?from))) (at end (base_at ?to)))))
