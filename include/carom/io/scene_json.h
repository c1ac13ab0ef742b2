// Scene files (docs/conventions.md §6): table, balls, cue strike, physics, frames.
#pragma once
#include <optional>
#include <string>

#include "carom/physics/model.h"
#include "carom/physics/state.h"
#include "carom/physics/strike.h"

namespace carom {

struct FramesSpec {
  double fps = 600.0;
  double until = -1.0;  // s; negative = "rest"
};

struct Scene {
  std::string source;  // file name (or "<string>") for messages
  Model model;
  State initial;  // before the strike
  std::optional<Strike> strike;
  FramesSpec frames;
  int cueBall = 0;  // the struck ball, or the first moving ball

  // The state right after the strike (the initial state when there is none).
  State struck() const;
};

// Parses a scene. Every error is an InputError naming the file and the JSON path of the key.
Scene parseScene(const std::string& text, const std::string& source = "<string>");
Scene loadScene(const std::string& path);

}  // namespace carom
