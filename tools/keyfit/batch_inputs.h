// The inputs of a batch (`keyfit reduce IN... -o OUTDIR/`): files and folders as given,
// folders searched recursively, and where each input's outputs go under OUTDIR.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "keyfit/result.h"

namespace keyfit::cli {

struct BatchInput {
  std::filesystem::path input;     // the file, as given or as found under a folder given
  std::filesystem::path relative;  // its place under OUTDIR: the name, or the path in its folder
};

// Files given directly are taken whatever clip format they are in (a .json key file too); a
// folder given is searched recursively, in sorted order, for capture files: every extension a
// clip reader takes except .json (a folder of results holds key files and summaries). Hidden
// files and folders (a name starting with '.') are left out. The order is the order given,
// each folder's files sorted by path. A path that does not exist, or a folder with no capture
// file, is an error naming it. The folder `outdir` is not searched: a batch run again with its
// OUTDIR inside an input folder does not take its own outputs (.bvh, .c3d) for inputs.
Result<std::vector<BatchInput>> discover_inputs(const std::vector<std::string>& given,
                                                const std::filesystem::path& outdir);

// The output of `input` in the format of `extension` (".json"): OUTDIR/relative with its
// extension replaced.
std::filesystem::path output_path(const std::filesystem::path& outdir, const BatchInput& input,
                                  const std::string& extension);

// --shard I/N: the shard I (0-based, 0 <= I < N) of N takes the inputs whose index in the
// discovered list is I modulo N, so that the N shards together take each input exactly once.
struct Shard {
  int index = 0;
  int count = 1;
};
// "3/16" -> {3, 16}; a usage error message otherwise.
Result<Shard> parse_shard(const std::string& text);
// Whether the input at `index` of the discovered list belongs to `shard`.
bool in_shard(std::size_t index, Shard shard);

}  // namespace keyfit::cli
