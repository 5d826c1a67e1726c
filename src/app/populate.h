// Synthesized populations into a database: N people drawn from a model, stored as subjects
// with fits, so that a sizing survey of a given population can be simulated and the scale of a
// national survey measured. Each body is measured (stature, Mosteller weight) for its subject's
// demographics; subjects are marked synthesized in their attributes ({"synthesized": {"model":
// ..., "seed": ..., "index": ...}}) and their fits' method is "synthesized".
//
// People are made in blocks (one GEMM for the bodies, measuring and encoding on every core)
// and each block is committed in one transaction, so a run that is stopped keeps whole people
// and `resume` finishes it without duplicates.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "app/conditions.h"
#include "store/sqlite.h"

namespace bodyspace::app {

/// People as a CSV gives them: a header of subject columns (sex, age_years, height_m,
/// weight_kg, ethnicity, or free attributes; names of letters, digits and '_'), one person a row.
struct People {
  std::filesystem::path path;
  std::vector<std::string> columns;
  struct Row {
    int line = 0;  ///< in the file, for messages
    std::vector<std::string> fields;
  };
  std::vector<Row> rows;
  /// The column's index, or -1.
  int column(const std::string& name) const;
};
/// 	hrow Error(input) naming the file and line: no header, a bad column name, a row of
/// another length, no rows.
People read_people_csv(const std::filesystem::path& path);
/// A field as a number, when it is one.
std::optional<double> number_field(const std::string& field);

struct PopulateOptions {
  std::string model;       ///< the model to draw from
  long count = 0;          ///< people to make (with a feature CSV: 0 = one a row)
  std::uint64_t seed = 1;  ///< the same seed, the same people
  double truncate_sigma = 3;  ///< each weight redrawn beyond this many standard deviations (0: never)
  /// Optional: the people to make, one a row; each body is drawn conditioned on the model's
  /// features at its row (evaluated by the Conditions handed to populate), and the row's values
  /// are the subject's demographics.
  const People* people = nullptr;
  std::optional<char> sex;  ///< for every person (else the CSV's, or the members' when they share one)
  std::string prefix;       ///< external ids are prefix + a 1-based index; default "<model>-s<seed>-"
  bool resume = false;      ///< skip people whose subject exists (a run that was stopped)
  bool progress = false;
};

struct PopulateSummary {
  long created = 0, skipped = 0;
  std::string first_id, last_id;
  double seconds = 0;
};

/// \throw Error(usage) for a model that does not exist, a count out of range, a sex the model
/// cannot give, subjects that exist already (without resume); Error(input) naming the CSV's
/// file and line for a malformed value; Error(database) when the database refuses (whole
/// blocks already committed stay).
/// `conditions` evaluates the model's features at the people's rows; it is needed only with
/// `options.people`.
PopulateSummary populate(store::Connection& db, const PopulateOptions& options, const Conditions* conditions = nullptr);

}  // namespace bodyspace::app
