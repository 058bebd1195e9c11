// The PDDL reader of the symbolic side (symbolic.h): the STRIPS subset with
// typing (and negative preconditions) that the exporters write, parsed into
// the data model of strips.h and checked for sense (known predicates with the
// right arity and types, known objects), errors naming file and line.
#pragma once

#include "reasoning/strips.h"

#include <string>

namespace motive {

/// (:requirements ...) (:types ...) (:predicates ...) (:action N :parameters
/// (...) :precondition (and ...) :effect (and ... (not ...)))); comments
/// after ';'. Names are kept as written. `file` names the text in errors.
StripsDomain ParsePddlDomain(const std::string& text, const std::string& file);
/// Parses a PDDL problem: (define (problem N) (:domain D) (:objects ...)
/// (:init ...) (:goal (and ...))), checked against `domain` (known
/// predicates with the right arity and types, known objects).
StripsProblem ParsePddlProblem(const std::string& text, const std::string& file, const StripsDomain& domain);

}  // namespace motive
