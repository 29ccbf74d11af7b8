#include "batch.h"

#include <fmt/format.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "batch_inputs.h"
#include "batch_report.h"
#include "batch_worker.h"
#include "cli.h"
#include "keyfit/io/file.h"
#include "keyfit/io/formats.h"
#include "progress.h"

namespace keyfit::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The formats of --format, checked: each a reduction output, none twice.
Result<std::vector<const FormatDescriptor*>> batch_formats(const BatchRequest& request) {
  if (request.formats.empty()) return Error{"--format: name at least one output format"};
  std::vector<const FormatDescriptor*> formats;
  for (std::string extension : request.formats) {
    if (extension.starts_with('.')) extension.erase(0, 1);
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    Result<const FormatDescriptor*> format = reduction_output_format("x." + extension);
    if (!format) {
      return Error{fmt::format("--format {}: not an output format; expected {}", extension,
                               builtin_formats().reduction_writer_extensions())};
    }
    if (std::find(formats.begin(), formats.end(), *format) != formats.end()) {
      return Error{fmt::format("--format names {} twice", (*format)->name)};
    }
    if (request.paper && reduction_keys(**format) == ReductionKeys::quaternion) {
      return Error{
          fmt::format("--format {}: {} needs quaternion keys, which only the default "
                      "method fits",
                      extension, (*format)->name)};
    }
    formats.push_back(*format);
  }
  return formats;
}

// The extension an output of `format` gets: the one --format named.
std::string extension_of(const std::string& named) {
  std::string extension = named.starts_with('.') ? named : "." + named;
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::string canonical_name(const fs::path& path) {
  std::error_code ec;
  return fs::weakly_canonical(fs::absolute(path), ec).string();
}

bool markers_only(const FormatDescriptor& format) {
  return format.reads.markers && !format.reads.clip;
}

// Why an input that `reader` reads cannot go into `format`, decided by the formats alone so that
// every shard and --skip-existing agree on the outputs: a clip of markers (C3D) needs a format
// that writes markers, and a skeleton's clip a format that is not for markers only (C3D).
std::string cannot_carry(const FormatDescriptor& format, const FormatDescriptor& reader) {
  if (markers_only(reader) && !format.writes.markers) {
    return fmt::format("{} needs a skeleton; {} holds markers only", format.name, reader.name);
  }
  if (!markers_only(reader) && markers_only(format)) {
    return fmt::format("{} holds marker points; {} holds a skeleton", format.name, reader.name);
  }
  return {};
}

// Every input's outputs, refusing an input of no clip format and two inputs that would write
// the same file or an output that is an input: usage errors, before anything runs.
Result<std::vector<PlannedFile>> plan_files(const BatchRequest& request,
                                            const std::vector<BatchInput>& inputs,
                                            const std::vector<const FormatDescriptor*>& formats) {
  std::set<std::string> input_paths;
  for (const BatchInput& input : inputs) input_paths.insert(canonical_name(input.input));
  std::map<std::string, std::string> writers;  // output -> the input that writes it
  if (!request.summary.empty()) writers[canonical_name(request.summary)] = "--summary";
  std::vector<PlannedFile> files;
  for (const BatchInput& input : inputs) {
    const FormatDescriptor* reader = builtin_formats().clip_reader(input.input);
    if (!reader)
      return Error{input.input.string() + ": " + unknown_clip_format(input.input, "input")};
    PlannedFile file{input, {}, {}, 0};
    std::error_code ec;
    file.bytes = fs::file_size(input.input, ec);
    for (std::size_t f = 0; f < formats.size(); ++f) {
      if (std::string reason = cannot_carry(*formats[f], *reader); !reason.empty()) {
        file.not_written.push_back({formats[f]->name, std::move(reason)});
        continue;
      }
      const fs::path output = output_path(request.outdir, input, extension_of(request.formats[f]));
      const std::string where = canonical_name(output);
      if (input_paths.contains(where)) {
        return Error{fmt::format("output {} is an input file; keyfit never overwrites its input",
                                 output.string())};
      }
      const auto [at, added] = writers.emplace(where, input.input.string());
      if (!added) {
        return Error{fmt::format("{} and {} would both write {}", at->second, input.input.string(),
                                 output.string())};
      }
      file.outputs.push_back(output);
    }
    files.push_back(std::move(file));
  }
  return files;
}

// A folder for the workers' summaries and error messages, removed at the end.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string name = (fs::temp_directory_path() / "keyfit-batch-XXXXXX").string();
    if (mkdtemp(name.data()) != nullptr) path_ = name;
  }
  ~ScratchFolder() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The error and warning lines a worker wrote ("keyfit: error: MESSAGE").
void read_worker_messages(const fs::path& errors, FileResult& result) {
  Result<std::string> text = read_text_file(errors);
  if (!text) return;
  std::string messages;
  std::size_t start = 0;
  while (start < text->size()) {
    std::size_t end = text->find('\n', start);
    if (end == std::string::npos) end = text->size();
    const std::string_view line(text->data() + start, end - start);
    start = end + 1;
    if (line.starts_with("keyfit: warning: ")) {
      result.warnings.emplace_back(line.substr(17));
    } else if (line.starts_with("keyfit: error: ")) {
      if (!messages.empty()) messages += "; ";
      messages += line.substr(15);
    }
  }
  result.error = messages;
}

class BatchRun {
 public:
  BatchRun(const BatchRequest& request, std::vector<PlannedFile> files, OptionValues options,
           int jobs, const fs::path& scratch)
      : request_(request),
        files_(std::move(files)),
        options_(std::move(options)),
        jobs_(jobs),
        scratch_(scratch),
        results_(files_.size()),
        progress_(request.progress, static_cast<int>(files_.size()), total_bytes()) {}

  void run() {
    std::size_t next = 0;
    while (next < files_.size() || !running_.empty()) {
      while (static_cast<int>(running_.size()) < jobs_ && next < files_.size()) start(next++);
      if (running_.empty()) continue;
      const bool bar = request_.progress == ProgressStyle::bar;
      std::optional<WorkerExit> ended = next_worker_exit(!bar);
      if (!ended) {
        progress_.tick();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      finish(*ended);
    }
    progress_.finish();
  }

  const std::vector<PlannedFile>& files() const { return files_; }
  const std::vector<FileResult>& results() const { return results_; }

 private:
  struct Running {
    std::size_t file = 0;
    Clock::time_point start;
  };

  std::uint64_t total_bytes() const {
    std::uint64_t bytes = 0;
    for (const PlannedFile& file : files_) bytes += file.bytes;
    return bytes;
  }

  void done(std::size_t i, FileResult result) {
    const FileFigures figures = figures_of(result.summary);
    results_[i] = std::move(result);
    progress_.file_done(result_line(files_[i], results_[i]), figures.frames, files_[i].bytes);
  }

  void fail(std::size_t i, std::string message) {
    FileResult result;
    result.error = std::move(message);
    done(i, std::move(result));
  }

  bool outputs_exist(const PlannedFile& file) const {
    std::error_code ec;
    return std::all_of(file.outputs.begin(), file.outputs.end(),
                       [&](const fs::path& output) { return fs::is_regular_file(output, ec); });
  }

  // The worker's options: the command's, then the file's own settings file over them.
  Result<OptionValues> options_for(const PlannedFile& file) const {
    OptionValues options = options_;
    if (const std::optional<fs::path> beside = settings_file_beside(file.input.input)) {
      Result<OptionValues> own = apply_settings_file(*beside, request_.settable, options);
      if (!own) return own.error();
      options = std::move(*own);
    }
    // --fps and --skeleton are for the inputs that take them (AMC), not the others.
    if (const FormatDescriptor* reader = builtin_formats().clip_reader(file.input.input)) {
      if (!reader->takes.fps) options.erase("fps");
      if (!reader->takes.skeleton) options.erase("skeleton");
    }
    return options;
  }

  void start(std::size_t i) {
    const PlannedFile& file = files_[i];
    if (file.outputs.empty()) {
      std::string reason;
      for (const PlannedFile::Skipped& skipped : file.not_written) {
        reason += (reason.empty() ? "" : "; ") + skipped.reason;
      }
      return fail(i, fmt::format("{}: no output format of --format can carry it: {}",
                                 file.input.input.string(), reason));
    }
    if (request_.skip_existing && outputs_exist(file)) {
      FileResult skipped;
      skipped.state = FileState::skipped;
      return done(i, std::move(skipped));
    }
    Result<OptionValues> options = options_for(file);
    if (!options) return fail(i, options.error().message);
    for (const fs::path& output : file.outputs) {
      std::error_code ec;
      fs::create_directories(output.parent_path(), ec);
      if (ec) {
        return fail(i, fmt::format("{}: cannot create folder {}: {}", output.string(),
                                   output.parent_path().string(), ec.message()));
      }
    }
    std::vector<std::string> arguments = {"keyfit", "reduce", "-q", "--summary",
                                          summary_of(i).string()};
    for (const fs::path& output : file.outputs) {
      arguments.push_back("-o");
      arguments.push_back(output.string());
    }
    for (std::string& word : option_words(*options)) arguments.push_back(std::move(word));
    arguments.push_back("--");  // an input named "-x.bvh" is still an input
    arguments.push_back(file.input.input.string());
    Result<pid_t> pid = spawn_worker(program_, arguments, errors_of(i));
    if (!pid) return fail(i, pid.error().message);
    running_[*pid] = {i, Clock::now()};
  }

  void finish(const WorkerExit& ended) {
    const auto at = running_.find(ended.pid);
    if (at == running_.end()) return;  // not one of ours
    const std::size_t i = at->second.file;
    FileResult result;
    result.seconds = std::chrono::duration<double>(Clock::now() - at->second.start).count();
    result.peak_kib = ended.peak_kib;
    running_.erase(at);
    read_worker_messages(errors_of(i), result);
    if (ended.exit_code == kExitSuccess) {
      Result<std::string> text = read_text_file(summary_of(i));
      result.summary = text ? nlohmann::json::parse(*text, nullptr, false) : nlohmann::json();
      if (result.summary.is_object()) {
        result.state = FileState::ok;
      } else {
        result.summary = nullptr;
        result.error =
            fmt::format("{}: the worker wrote no summary", files_[i].input.input.string());
      }
    } else if (result.error.empty()) {
      result.error = ended.signal != 0
                         ? fmt::format("{}: its worker was killed by signal {} (out of memory?)",
                                       files_[i].input.input.string(), ended.signal)
                         : fmt::format("{}: its worker failed with status {}",
                                       files_[i].input.input.string(), ended.exit_code);
    }
    done(i, std::move(result));
  }

  fs::path summary_of(std::size_t i) const { return scratch_ / fmt::format("{}.json", i); }
  fs::path errors_of(std::size_t i) const { return scratch_ / fmt::format("{}.err", i); }

  const BatchRequest& request_;
  std::vector<PlannedFile> files_;
  OptionValues options_;
  int jobs_;
  fs::path scratch_;
  fs::path program_ = own_executable();
  std::vector<FileResult> results_;
  std::map<pid_t, Running> running_;
  BatchProgress progress_;
};

int cores() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Every worker's options: --settings FILE, the command line over it, and --threads to share
// the cores between the jobs unless one of them gives it.
Result<OptionValues> worker_options(const BatchRequest& request, int jobs) {
  OptionValues options;
  if (!request.settings.empty()) {
    Result<OptionValues> read = apply_settings_file(request.settings, request.settable, {});
    if (!read) return read.error();
    options = std::move(*read);
  }
  for (const auto& [name, values] : request.options) set_option(options, name, values);
  if (!options.contains("threads")) {
    options["threads"] = {std::to_string(std::max(1, cores() / jobs))};
  }
  return options;
}

}  // namespace

bool is_batch(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  std::error_code ec;
  if (inputs.size() > 1) return true;
  if (!inputs.empty() && fs::is_directory(inputs.front(), ec)) return true;
  // Only a lone -o: "-o k.json -o folder/" stays a single run that fails on the folder.
  return outputs.size() == 1 &&
         (outputs.front().ends_with('/') || fs::is_directory(outputs.front(), ec));
}

int run_batch(const BatchRequest& request) {
  std::error_code ec;
  if (!request.outdir.ends_with('/') && !fs::is_directory(request.outdir, ec)) {
    return report_usage_error(
        fmt::format("-o {}: with several inputs or a folder, -o names the output folder: end it "
                    "with / ({}/) or create it first",
                    request.outdir, request.outdir),
        "reduce");
  }
  Result<std::vector<const FormatDescriptor*>> formats = batch_formats(request);
  if (!formats) return report_usage_error(formats.error().message, "reduce");
  Shard shard;
  if (!request.shard.empty()) {
    Result<Shard> parsed = parse_shard(request.shard);
    if (!parsed) return report_usage_error(parsed.error().message, "reduce");
    shard = *parsed;
  }
  Result<std::vector<BatchInput>> inputs = discover_inputs(request.inputs, request.outdir);
  if (!inputs) return report_failure(inputs.error());
  Result<std::vector<PlannedFile>> planned = plan_files(request, *inputs, *formats);
  if (!planned) return report_usage_error(planned.error().message, "reduce");
  std::vector<PlannedFile> files;
  for (std::size_t i = 0; i < planned->size(); ++i) {
    if (in_shard(i, shard)) files.push_back((*planned)[i]);
  }
  const int jobs = std::clamp(request.jobs > 0 ? request.jobs : cores(), 1,
                              std::max<int>(1, static_cast<int>(files.size())));
  Result<OptionValues> options = worker_options(request, jobs);
  if (!options) return report_failure(options.error());
  // The summary is written last: a folder it cannot go in fails the batch before it runs.
  if (const fs::path summary(request.summary); !request.summary.empty() &&
                                               summary.has_parent_path() &&
                                               !fs::is_directory(summary.parent_path(), ec)) {
    return report_failure(
        Error{fmt::format("{}: cannot create the summary: folder {} does not exist",
                          request.summary, summary.parent_path().string())});
  }
  fs::create_directories(request.outdir, ec);
  if (ec) {
    return report_failure(
        Error{fmt::format("{}: cannot create output folder: {}", request.outdir, ec.message())});
  }
  ScratchFolder scratch;
  if (scratch.path().empty()) return report_failure(Error{"cannot create a temporary folder"});

  const Clock::time_point start = Clock::now();
  BatchRun run(request, std::move(files), std::move(*options), jobs, scratch.path());
  run.run();
  const BatchTotals totals{std::chrono::duration<double>(Clock::now() - start).count(), jobs};
  print_batch_table(run.files(), run.results(), totals);
  if (!request.summary.empty()) {
    if (Status written = write_file_atomically(request.summary,
                                               batch_summary(run.files(), run.results(), totals));
        !written) {
      return report_failure(written.error());
    }
    fmt::print("wrote {}\n", request.summary);
  }
  const bool failed = std::any_of(run.results().begin(), run.results().end(),
                                  [](const FileResult& r) { return r.state == FileState::failed; });
  return failed ? kExitFailure : kExitSuccess;
}

}  // namespace keyfit::cli
