// Coregistration (issue 35; Hirshberg et al., ECCV 2012): the fits of a population and its
// model learned together. A round builds a model of each sex from the newest fits of the
// scanned subjects, then refits every one of their scans with that model as the prior (the
// articulated fit in the model's space to the scan and its markers, or the markerless search
// for a scan without markers, then the non-rigid registration from that body), and stores the
// new fits beside the old; rounds repeat until the fits stop moving. What one fit got wrong
// alone the others' model pulls back; what every fit shares stays (docs/registration.md).
//
// Each refit is committed in its own transaction with its round's record, so a run that is
// killed loses only the refits in flight, and the next run finishes the round it left.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "scan/markers.h"
#include "store/body_codec.h"
#include "store/sqlite.h"

namespace bodyspace::app {

struct CoregistrationOptions {
  int rounds = 3;          ///< rounds to run (a round left unfinished by an earlier run counts as one)
  int components = 20;     ///< of each round's models
  double until_mm = 0.25;  ///< converged once a round moves the fits less than this (mean vertex distance)
  int jobs = 1;            ///< scans refitted at once
  double marker_sigma_m = scan::kMarkerSigmaMetres;
  store::CodecOptions codec;
  bool progress = true;  ///< on a terminal
};

/// One sex's model of a round: built from the fits before the round.
struct RoundModel {
  std::string name;
  int members = 0;
  double variance_explained = 0;  ///< compactness: the share of the fits' variance its components keep
  double spread_mm = 0;           ///< the fits' RMS distance from their mean, per vertex
  double generalisation_mm = 0;   ///< leave-one-out: a fit left out reconstructed by the others' components (RMS per vertex)
};

struct RefitFailure {
  std::string subject, reason;
};

struct RoundReport {
  int round = 0;
  int components = 0;
  int subjects = 0;       ///< those the round refits
  int refitted = 0;       ///< so far, by every run (fewer than `subjects` while unfinished, or when subjects were deleted)
  int refitted_now = 0;   ///< in this run (fewer than `refitted` when it resumed a round)
  bool finished = false;  ///< every subject refitted (false: failures, rerun to finish)
  bool abandoned = false; ///< closed unfinished by abandon_round
  std::map<char, RoundModel> models;
  double movement_mean_mm = 0, movement_max_mm = 0;  ///< each fit's mean vertex distance from the one before
  std::string movement_max_subject;
  /// mesh::area_distortion of the 99th-percentile triangle: the largest over the new fits, and
  /// over the ones before; and of the worst triangle (a crumpled toe or finger, in any fit).
  double area_distortion = 1, area_distortion_before = 1;
  std::string area_distortion_subject;
  double worst_triangle = 1, worst_triangle_before = 1;
  double seconds = 0;  ///< in this run
  std::vector<RefitFailure> failures;
  /// The report as stored in registration_rounds.report (metres and mm as named).
  std::string json() const;
};

struct CoregistrationSummary {
  std::vector<RoundReport> rounds;  ///< run now
  bool converged = false;           ///< the last finished round moved the fits less than until_mm
  std::string stopped_because;      ///< in words
  std::vector<std::string> notes;   ///< what the run did otherwise than asked (a resumed round keeps its component count)
};

/// Runs rounds on the database's scanned subjects (those whose newest fit is of a stored scan).
/// \throw Error(usage) for too few fits of a sex for the component count, bad options, a
///        model of a round's name that is not coregistration's; Error(input) for scans missing
///        or changed since their fit (named, nothing stored); Error(database) when writing fails
///        (the refits committed stay, and a rerun finishes the round).
CoregistrationSummary coregister(store::Connection& db, const CoregistrationOptions& options);

/// Closes the unfinished round with the refits it has (when it cannot be finished: its model
/// was dropped), so that the next run begins a new one. Returns its number.
/// \throw Error(usage) when no round is unfinished.
int abandon_round(store::Connection& db);

/// The rounds stored, as their reports (unfinished rounds with what they have so far).
std::vector<RoundReport> stored_rounds(const store::Connection& db);

}  // namespace bodyspace::app
