#pragma once
// Loading and validating configuration files (Protobuf text format).
//
// Validation happens once, here: syntax, unknown fields, types, and the
// (min)/(max) ranges declared in idl/ehs_config.proto, plus cross-field rules
// (rod smaller than bore, Pr < Ps, ...). Any problem throws ConfigError naming
// file, line, field and value; callers print it and exit non-zero before they
// start anything (in particular before joining a DDS domain).

#include <string>

#include <google/protobuf/message.h>

#include "config/config_error.h"
#include "idl/ehs_config.pb.h"

namespace ehs::config {

// Parses `text` (named `origin` in errors) into `msg` and validates it.
void parse_text(const std::string& text, const std::string& origin, google::protobuf::Message* msg);

// Reads and validates a file. Throws ConfigError (also when unreadable).
void load_file(const std::string& path, google::protobuf::Message* msg);

Scenario load_scenario(const std::string& path);

// A preset name ("stable", "paper") names configs/gains/<name>.pbtxt; anything
// with a '/' or ending in .pbtxt is a file path and is returned as is.
std::string gains_preset_file(const std::string& preset);

// Merges a gains preset (a ControllerConfig text file) under scenario.controller:
// fields the scenario sets itself keep their values, the preset fills the rest.
void apply_gains_preset(const std::string& path, Scenario* scenario);

// Merges `text` (a Scenario in text format, named `origin` in errors) on top of
// `scenario` and validates the result. A repeated field the override gives
// replaces the scenario's list (`load { step { time_s: 5 } }` leaves one step,
// not two); other fields merge as Protobuf does (set fields overwrite, nested
// messages merge field by field).
void apply_override(const std::string& text, const std::string& origin, Scenario* scenario);

// Resolves a shipped file name ("condition1_nominal.pbtxt", "gains/paper.pbtxt"):
// an existing path is returned as is; otherwise it is looked up in $EHS_CONFIG_DIR
// and then in the source tree's configs/ folder.
std::string resolve_config_path(const std::string& name);

// Range and cross-field checks on an already parsed message (origin names the source).
void validate(const google::protobuf::Message& msg, const std::string& origin);

}  // namespace ehs::config
