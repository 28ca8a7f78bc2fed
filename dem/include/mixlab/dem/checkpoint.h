#pragma once
// Checkpoints of a DEM run (docs/reliability.md "Checkpoint and resume"): the complete
// state of a Simulation (Simulation::save_state), where its run stands (RunProgress), the time
// series recorded so far and the application's own context text, in one binary file that a later
// process restores to continue the run with the same bits as if it had never stopped.
//
// File layout (all integers little-endian, doubles as their IEEE-754 bit pattern, so a checkpoint
// restores bit for bit):
//   offset  size  field
//        0     8  magic "MXLBCKPT"
//        8     4  format version (checkpoint_format_version)
//       12     4  dem::model_version() of the engine that wrote it
//       16     8  model hash (model_hash: FNV-1a 64 over a canonical encoding of the Model)
//       24     8  payload size P
//       32     P  payload (Simulation state, RunProgress, TimeSeries, context)
//     32+P     4  CRC-32 (the zip/PNG polynomial 0x04C11DB7, reflected) of bytes [0, 32+P)
// A file is written to a temporary name, fsync'ed, renamed into place and the folder fsync'ed
// (atomic_file.h), so a crash at any point leaves either the old set of checkpoints or the new
// one, never half a file under a checkpoint name. A file that is not exactly this (truncated, a
// flipped byte, another format version or engine version, another model) is refused with a
// CheckpointError naming it.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mixlab/dem/errors.h"
#include "mixlab/dem/measure.h"
#include "mixlab/dem/model.h"
#include "mixlab/dem/simulation.h"

namespace mixlab::dem {

/// A checkpoint that cannot be used: unreadable, truncated, corrupt (checksum), another format or
/// engine version, or written for another model. Bad input (exit code 2 at the CLI); the message
/// starts with the file name and says what is wrong.
class CheckpointError : public DemInputError {
 public:
  using DemInputError::DemInputError;
};

inline constexpr std::uint32_t checkpoint_format_version = 1;

/// Little-endian encoder of the checkpoint payload.
class ByteWriter {
 public:
  void u8(std::uint8_t v);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void f64(double v);  // the IEEE-754 bit pattern, so NaN payloads and -0.0 survive
  void text(const std::string& s);
  void bytes(const std::vector<std::uint8_t>& b);  // length-prefixed
  void u8s(const std::vector<std::uint8_t>& v);
  void u32s(const std::vector<std::uint32_t>& v);
  void f64s(const std::vector<double>& v);
  const std::vector<std::uint8_t>& data() const { return out_; }

 private:
  std::vector<std::uint8_t> out_;
};

/// Decoder matching ByteWriter. Every read checks the remaining length; a short or inconsistent
/// buffer throws CheckpointError("<what>: ..."), never reads past the end.
class ByteReader {
 public:
  ByteReader(const std::vector<std::uint8_t>& data, std::string what);
  std::uint8_t u8();
  std::uint32_t u32();
  std::uint64_t u64();
  double f64();
  std::string text();
  std::vector<std::uint8_t> bytes();
  std::vector<std::uint8_t> u8s();
  std::vector<std::uint32_t> u32s();
  std::vector<double> f64s();
  /// A count written by u64 that must fit the remaining bytes at `element_size` bytes each.
  std::size_t count(std::size_t element_size);
  bool at_end() const { return pos_ == data_.size(); }
  std::size_t position() const { return pos_; }
  /// Throws CheckpointError("<what>: <why> (at payload byte N)").
  [[noreturn]] void fail(const std::string& why) const;

 private:
  void need(std::size_t bytes);
  const std::vector<std::uint8_t>& data_;
  std::size_t pos_ = 0;
  std::string what_;
};

/// CRC-32 (ISO-HDLC: zip, PNG) of `size` bytes; crc32("123456789") = 0xCBF43926.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size);

/// FNV-1a 64-bit hash over a canonical encoding of every field of the Model (disks, bonds,
/// walls with their servo, groups, contact table, ball stiffnesses, thickness). Two models with
/// the same hash are the same model for a checkpoint; it is not a cryptographic hash.
std::uint64_t model_hash(const Model& model);

/// What a checkpoint carries besides the Simulation state.
struct CheckpointData {
  RunProgress progress;  // where Simulation::run stands (RunOptions::resume)
  TimeSeries series;     // the rows recorded so far
  std::string context;   // the application's own text (e.g. the CLI's run options), compared by it
};

/// The file of the checkpoint taken after `step` steps in `dir`: checkpoint-<12-digit step>.bin,
/// so the names sort by step.
std::filesystem::path checkpoint_path(const std::filesystem::path& dir, std::size_t step);

/// The checkpoint files in `dir` (names as checkpoint_path makes them; temporary files ignored),
/// newest (highest step) first; empty if there are none or `dir` does not exist.
std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& dir);

/// Encodes sim's complete state and `data` as one checkpoint file (layout above) in memory.
std::vector<std::uint8_t> encode_checkpoint(const Simulation& sim, const CheckpointData& data);

/// Writes the checkpoint of sim after sim.step_count() steps to checkpoint_path(dir, step)
/// (write_file_atomic, atomic_file.h), then deletes all but the newest `keep` checkpoint files of
/// `dir` (keep >= 1, so the newest complete one always survives). Returns the file written.
/// DemOutputError if it cannot be written, DemInputError for keep = 0.
std::filesystem::path save_checkpoint(const std::filesystem::path& dir, const Simulation& sim,
                                      const CheckpointData& data, std::size_t keep = 2);

/// Reads `file`, checks magic, format version, engine version, length, CRC-32 and that it was
/// written for sim's model (model_hash), then restores sim's state (Simulation::restore_state)
/// and returns the rest. sim must have been constructed from the same Model and options as the
/// one that was saved. Throws CheckpointError naming the file and the problem.
CheckpointData restore_checkpoint(const std::filesystem::path& file, Simulation& sim);

/// What restore_newest_checkpoint restored.
struct RestoredCheckpoint {
  std::filesystem::path file;  // the checkpoint whose state sim now has
  CheckpointData data;         // its contents (restore_checkpoint)
  /// The refusal of the newest checkpoint when an older one was restored instead (say a disk
  /// error corrupted the newest), for the caller to report; empty when the newest was used.
  std::optional<CheckpointError> newer_refused;
};

/// Resumes from the newest good checkpoint of `dir`: tries its checkpoint files newest first
/// (list_checkpoints), restoring each into sim (restore_checkpoint) and passing its data to
/// `accept` (when given), until one is restored and accepted; a CheckpointError from either
/// refuses that file and the next older one is tried, so finished work is not lost to one bad
/// file. Any other exception from `accept` propagates at once. Returns std::nullopt when `dir` has
/// no checkpoint files; when every one is refused, throws the newest one's CheckpointError. sim's
/// state is that of the returned checkpoint (after a refusal it may hold a refused one's).
std::optional<RestoredCheckpoint> restore_newest_checkpoint(
    const std::filesystem::path& dir, Simulation& sim,
    const std::function<void(const std::filesystem::path& file, const CheckpointData& data)>&
        accept = {});

}  // namespace mixlab::dem
