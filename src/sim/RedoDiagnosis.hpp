// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file RedoDiagnosis.hpp
/// Why an error-controlled step was redone (issue 34): where its largest local error sat (a
/// particle's position, a contact's slip, or the affine motion of a rate change), and whether the
/// pairs there changed contact state inside the step (apart at its start and overlapping at its
/// end: an onset; the reverse: a release) or moved on or off a Coulomb cone. Observing only:
/// it writes its own buffers, never the simulation's, so trajectories stay bit-identical.
#include <array>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "neighbors/PairGeometry.hpp"
#include "physics/Contacts.hpp"

namespace shearjam {

/// The causes, in the order they are tested: an onset or a release at the worst error's place,
/// else a cone change there, else none of these; `Unusable`: a trial state that could not be
/// solved or overlapped beyond the abort.
enum class RedoCause { Onset = 0, Release, Cone, Other, Unusable };
constexpr int kRedoCauses = 5;

/// Redone steps by cause (checkpointed with the controller's state).
struct RedoCounts {
  std::array<long, kRedoCauses> n{};
  long& operator[](RedoCause c) { return n[static_cast<int>(c)]; }
  long operator[](RedoCause c) const { return n[static_cast<int>(c)]; }
  long total() const {
    long t = 0;
    for (long v : n) t += v;
    return t;
  }
};

/// What the step's trial saw. Geometry and springs are those of the step itself: `x0`, `start`
/// and `from` at its start, `lastGeom` and `lastState` of its last velocity evaluation (what the
/// error estimate used), `U` the velocities and `rate` of its result, `U0` and `rate0` the first.
struct StepTrial {
  const NeighborList* list = nullptr;
  const ContactHistory* history = nullptr;  ///< for the mirror entries (state: the last stage's)
  const ContactLaw* law = nullptr;
  View1<double> radius;
  Box start;
  Positions x0;
  ContactStates from;
  PairGeometries lastGeom;
  View2<double> U, dU;  ///< dU = U − U0 (the estimate's difference)
  double rate = 0, rate0 = 0, dt = 0, error = 0, largestRadius = 0;
  bool coneBounded = false;  ///< the estimate bounds each stretch by its cone (error_model)
};

/// One diagnosed redo (or, with the log on, one accepted step: cause Other, no location).
struct RedoRecord {
  RedoCause cause = RedoCause::Other;
  double dt = 0, error = 0;  ///< the trial's
  char where = '-';    ///< 'x' a position, 's' a sliding slip, 'r' a rolling slip, 'g' the rate
  int i = -1, j = -1;  ///< the worst particle (j = −1) or pair; the pair the cause names
  int pi = -1, pj = -1;
  double located = 0;          ///< the largest term found (equals the estimate's error)
  double h0 = 0, h1 = 0;       ///< gap of the named pair at the step's start and end [a]
  int flags0 = 0, flags1 = 0;  ///< its contact flags at the start and at the end (constrained)
  int onsets = 0, releases = 0, cones = 0;  ///< such pairs anywhere in the step
  double closestApproach = 0;  ///< the smallest end gap among the step's onsets (most negative)
  /// With the log on: the named pair's contact began k accepted steps before this one (1: in
  /// the last), k ≤ kAges; 0: earlier, or never apart since the log began.
  int age = 0;
  /// The estimate with each spring's stretch term bounded by its cone's diameter, 2 μ F_n / k
  /// (a capped force cannot be off by more): what a cone-aware estimate would have measured.
  double coneBounded = 0;
  std::vector<std::pair<int, int>> onsetPairs;  ///< (i < j) of the step's onsets, sorted
};

class RedoDiagnosis {
 public:
  /// Diagnoses a rejected (or, `locate` false, an accepted) trial.
  RedoRecord diagnose(const StepTrial& t, bool locate = true);
  /// Appends a record to the log (environment SHEARJAM_REDO_LOG=path; off when unset).
  void log(long step, double strain, int stages, double tol, bool accepted, const RedoRecord& r);
  bool logging() const { return !path_.empty(); }

 private:
  std::string path_ = initialPath();
  std::ofstream out_;
  static std::string initialPath();
  static constexpr int kAges = 4;
  std::vector<std::vector<std::pair<int, int>>>
      recentOnsets_;  ///< last accepted steps', newest first
  Positions xEnd_;
  PairGeometries gStart_, gEnd_;
  ContactStates sEnd_;
};

const char* redoCauseName(RedoCause c);

}  // namespace shearjam
