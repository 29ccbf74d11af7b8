// Batch mode of `keyfit reduce`: several inputs (files and folders) reduced by worker
// processes, outputs mirrored under one folder, a final table and a batch summary
// (docs/batch.md).
#pragma once

#include <string>
#include <vector>

#include "progress.h"
#include "settings_file.h"

namespace keyfit::cli {

struct BatchRequest {
  std::vector<std::string> inputs;   // files and folders, as given
  std::string outdir;                // -o OUTDIR/
  std::vector<std::string> formats;  // --format json,glb: output extensions without the dot
  int jobs = 0;                      // --jobs; 0 = one per core
  std::string summary;               // --summary FILE.json; empty when not asked
  bool skip_existing = false;
  std::string shard;                             // --shard I/N; empty = every input
  std::string settings;                          // --settings FILE; empty when not given
  ProgressStyle progress = ProgressStyle::none;  // --progress, with --quiet
  bool paper = false;                            // the command line asks for --method paper
  OptionValues options;                          // the fitting options given on the command line
  SettableOptions settable;                      // the options a settings file may set
};

// Decides whether a `reduce` command line is a batch: more than one input, an input that is a
// folder, or a single -o naming a folder (ending in '/' or an existing folder).
bool is_batch(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

// Runs the batch; returns the exit status: 2 for a usage error before anything ran, 1 when any
// file failed (the others are done), 0 otherwise.
int run_batch(const BatchRequest& request);

}  // namespace keyfit::cli
