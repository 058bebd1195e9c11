// The symbolic side of goal-based imitation: a STRIPS model of the kitchen's
// operators (FORMATS.md "Operators": move, pour, cook) built from a Domain,
// a parser for the PDDL subset we write, and a small deterministic planner
// (A* over ground STRIPS states), so that a recognized goal can be handed to
// a robot in a different kitchen and checked end to end.
//
// The pieces, one header each (this one includes them all):
// - strips.h: the STRIPS data model (typed names, literals, operators,
//   domains, problems) and PddlError.
// - pddl_parser.h: the PDDL reader (over the S-expressions of sexpr.h).
// - grounding.h: ground actions of a problem.
// - symbolic_planner.h: A* over ground states; simulating plans.
// - kitchen_model.h: the STRIPS domain and problems of a kitchen (the model
//   is described at the top of that file).
#pragma once

#include "reasoning/grounding.h"
#include "reasoning/kitchen_model.h"
#include "reasoning/pddl_parser.h"
#include "reasoning/strips.h"
#include "reasoning/symbolic_planner.h"
