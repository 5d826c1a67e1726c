// Calibration of the stored measurements, as ISO 20685-1 practises it (`bodyspace calibrate`):
// from people measured both ways (the database's measurements of their fits, and a reference:
// a tape, a caliper, a reference body), each measurement's bias (stored minus reference) with
// its 95 % interval. Some of the people are held out: the biases come from the rest, and the
// held-out people are judged before and after, as ISO 20685-1 judges a scanner (the 95 %
// interval of the mean difference within the allowance of the measurement's class), so the
// verdict is on people the calibration did not see. The biases are stored with the
// reference's provenance; `calibrated_bodies` applies them to every stored measurement, and so
// to those stored later.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "anthropometry/iso_20685.h"
#include "store/sqlite.h"

namespace bodyspace::app {

/// A reference file: CSV with a header `subject,<measurement>_<unit>,...`: the subject's id as
/// imported, then one column a measurement, named by the set's names or aliases with its unit
/// (`waist_girth_mm`, `stature_cm`, `hip_m`); an empty cell is a measurement not taken.
struct ReferencePerson {
  int line = 0;
  std::string subject;
  std::vector<double> values_m;  ///< one a column, metres; NaN where not taken
};
struct ReferenceTable {
  std::filesystem::path path;
  std::string hash;                       ///< FNV-1a 64 of the file's bytes (hex)
  std::vector<std::string> measurements;  ///< the set's names, one a column
  std::vector<std::string> headers;       ///< the columns as the file names them
  std::vector<ReferencePerson> people;
};

/// \throw Error(input) naming the file, and the line and column at fault: no `subject` column,
/// an unknown measurement or unit, a column twice, a subject twice, a value that is not a
/// number or not a body's measurement in its column's unit, no people.
ReferenceTable parse_reference(std::string_view text, const std::filesystem::path& path);
ReferenceTable read_reference(const std::filesystem::path& path);

struct CalibrationOptions {
  double hold_out = 0.3;   ///< the share of the people judged, not calibrated on (0: none)
  std::uint64_t seed = 1;  ///< which people are held out
  bool dry_run = false;    ///< report, store nothing
};

/// The fewest people a measurement's bias is taken from.
inline constexpr int kMinCalibrationPeople = 10;

struct CalibratedMeasurement {
  std::string name, column;
  anthropometry::IsoClass iso = anthropometry::IsoClass::height;
  double allowance_m = 0;
  anthropometry::Agreement calibration;  ///< stored minus reference on the calibration people: the bias is its mean
  /// Whether the bias is applied: only where its 95 % interval excludes zero (an insignificant
  /// bias taken off adds its own error, and can turn a pass into a failure).
  bool applied = false;
  double applied_bias_m() const { return applied ? calibration.mean_m : 0.0; }
  std::optional<anthropometry::Agreement> held_out_before, held_out_after;  ///< on the held-out people (>= 2 measured)
};

struct CalibrationReport {
  std::int64_t id = 0;  ///< the stored calibration's (0: a dry run)
  int people = 0, calibration_people = 0, held_out_people = 0;
  std::vector<CalibratedMeasurement> measurements;  ///< in the set's order
  /// What is stored as the calibration's report, and printed by --json.
  std::string json() const;
};

/// Matches the reference's people to the database's subjects (their newest fit's stored
/// measurements), takes the biases, judges the held-out people, and stores the calibration
/// (unless a dry run), replacing the one in force.
/// \throw Error(input) naming the reference's line for a subject the database does not hold
/// or whose fit has no stored measurements, or a value less than half or more than twice the
/// stored one (a column in another unit than its name says), Error(data) naming a measurement that fewer than
/// kMinCalibrationPeople people have both ways; nothing is stored then.
CalibrationReport calibrate(store::Connection& db, const ReferenceTable& reference, const CalibrationOptions& options);

}  // namespace bodyspace::app
