#include "winglbm/app/run_profile.hpp"

#include <algorithm>
#include <cstdio>

#include "winglbm/io/json.hpp"

namespace winglbm {

double RunProfile::total_seconds() const {
  return (stop_ >= start_ ? stop_ : MPI_Wtime()) - start_;
}

std::vector<RunProfile::Row> RunProfile::rows() const {
  using P = TwoLevelProfile;
  const double* t = two_level_phases_.seconds;
  std::vector<Row> r;
  if (two_level_) {
    // The grid step's phases less each level's halo exchange, which its step holds.
    r.push_back({"coarse_sweep", "coarse sweep", t[P::coarse_step] - halo_coarse_});
    r.push_back({"fine_sweep", "fine sweeps (+ restriction filter)",
                 t[P::fine_step_1] + t[P::fine_step_2] - halo_fine_});
    r.push_back({"interface_c2f", "interface coarse->fine",
                 t[P::post_complete] + t[P::fill_1] + t[P::fill_2]});
    r.push_back({"interface_f2c", "interface fine->coarse", t[P::restrict_]});
  } else {
    r.push_back({"fine_sweep", "sweep",
                 seconds_[grid_step] - seconds_[ib] - seconds_[ib_wait] - halo_fine_});
  }
  r.push_back({"halo_exchange", "halo exchange (in its calls)", halo_coarse_ + halo_fine_});
  r.push_back({"immersed_boundary", "immersed boundary", seconds_[ib] - seconds_[ib_sums]});
  r.push_back({"immersed_boundary_sums", "immersed boundary, sums over ranks", seconds_[ib_sums]});
  r.push_back({"rank_wait_before_ib", "ranks' wait before the IB (barrier)", seconds_[ib_wait]});
  r.push_back({"body_follow", "body and block following", seconds_[body_follow]});
  r.push_back({"history", "history rows, progress", seconds_[history]});
  r.push_back({"field_files", "field files", seconds_[fields]});
  r.push_back({"checkpoints", "checkpoints", seconds_[checkpoint]});
  r.push_back({"health_checks", "health checks", seconds_[health]});
  double named = 0;
  for (const Row& row : r) named += row.seconds;
  r.push_back({"other", "other", total_seconds() - named});
  return r;
}

double RunProfile::ib_share_of_step() const {
  return seconds_[grid_step] > 0 ? seconds_[ib] / seconds_[grid_step] : 0;
}

double RunProfile::wait_share_of_step() const {
  return seconds_[grid_step] > 0 ? seconds_[ib_wait] / seconds_[grid_step] : 0;
}

double RunProfile::ib_work_share_of_step() const {
  return seconds_[grid_step] > 0 ? (seconds_[ib] - seconds_[ib_sums]) / seconds_[grid_step] : 0;
}

void RunProfile::gather_ranks(MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::vector<double> mine;
  for (const Row& r : rows()) mine.push_back(r.seconds);
  const int n = int(mine.size());
  std::vector<double> all(rank == 0 ? std::size_t(n) * size : 0);
  MPI_Gather(mine.data(), n, MPI_DOUBLE, all.data(), n, MPI_DOUBLE, 0, comm);
  if (rank != 0) return;
  ranks_ = size;
  least_.assign(n, 0);
  most_.assign(n, 0);
  most_rank_.assign(n, 0);
  for (int k = 0; k < n; ++k) {
    least_[k] = most_[k] = all[k];
    for (int r = 1; r < size; ++r) {
      const double v = all[std::size_t(r) * n + k];
      least_[k] = std::min(least_[k], v);
      if (v > most_[k]) {
        most_[k] = v;
        most_rank_[k] = r;
      }
    }
  }
}

std::string RunProfile::table() const {
  const double total = total_seconds();
  const double per_step = steps_ > 0 ? 1e3 / double(steps_) : 0;
  std::string s;
  char line[160];
  std::snprintf(line, sizeof line,
                "profile     where the wall time went (rank 0): %.3f s, %lld steps%s\n", total,
                steps_, two_level_ ? " (coarse steps of 2 fine steps)" : "");
  s += line;
  const bool spread = ranks_ > 1;
  std::snprintf(line, sizeof line, "            %-36s %10s %7s %9s%s\n", "phase", "seconds",
                "share", "ms/step", spread ? "  over the ranks: least, most (rank)" : "");
  s += line;
  auto add = [&](const std::string& name, double seconds, int k) {
    std::snprintf(line, sizeof line, "            %-36s %10.3f %5.1f %% %9.3f", name.c_str(),
                  seconds, total > 0 ? 100 * seconds / total : 0.0, seconds * per_step);
    s += line;
    if (spread && k >= 0) {
      std::snprintf(line, sizeof line, "  %10.3f %10.3f (%d)", least_[k], most_[k], most_rank_[k]);
      s += line;
    }
    s += "\n";
  };
  int k = 0;
  for (const Row& r : rows()) add(r.name, r.seconds, k++);
  add("total", total, -1);
  char ib_line[320];
  std::snprintf(ib_line, sizeof ib_line,
                "            immersed boundary: %.1f %% of the time step (the grid step with it), "
                "%.1f %% without its sums over the ranks; the ranks' wait for the slowest before "
                "it %.1f %%\n",
                100 * ib_share_of_step(), 100 * ib_work_share_of_step(),
                100 * wait_share_of_step());
  s += ib_line;
  auto files = [&](const char* what, const Files& f) {
    if (f.count == 0) return;
    std::snprintf(line, sizeof line, "            %s: %d written, %.1f MB in %.3f s: %.0f MB/s\n",
                  what, f.count, f.bytes / 1e6, f.seconds, f.mb_per_s());
    s += line;
  };
  files("checkpoints", checkpoints_);
  if (commits_ > 0) {
    std::snprintf(
        line, sizeof line,
        "            checkpoints on disk (fsync, rename) in the background: %d in %.3f s: "
        "%.0f MB/s with the write\n",
        commits_, commit_seconds_, committed_mb_per_s());
    s += line;
  }
  files("field files", field_files_);
  return s;
}

std::string RunProfile::json() const {
  using json::number;
  json::Object phases;
  for (const Row& r : rows()) phases.add(r.key, number(r.seconds));
  auto files = [](const Files& f) {
    return json::Object()
        .add("count", number(f.count))
        .add("bytes", number(f.bytes))
        .add("write_seconds", number(f.seconds))
        .add("MB_per_s", number(f.mb_per_s()))
        .inline_text();
  };
  json::Object least, most;
  if (ranks_ > 0) {
    int k = 0;
    for (const Row& r : rows()) {
      least.add(r.key, number(least_[k]));
      most.add(r.key, number(most_[k]));
      ++k;
    }
  }
  json::Object o;
  o.add("clock", json::quote("rank 0, MPI_Wtime"))
      .add("total_seconds", number(total_seconds()))
      .add("steps", number(steps_))
      .add("phases", phases.inline_text())
      .add("ib_share_of_step", number(ib_share_of_step()))
      .add("ib_work_share_of_step", number(ib_work_share_of_step()))
      .add("rank_wait_share_of_step", number(wait_share_of_step()))
      .add("checkpoints", files(checkpoints_))
      .add("checkpoint_commits", json::Object()
                                     .add("count", number(commits_))
                                     .add("background_seconds", number(commit_seconds_))
                                     .add("MB_per_s_with_write", number(committed_mb_per_s()))
                                     .inline_text())
      .add("field_files", files(field_files_));
  if (ranks_ > 0)  // gathered at the end: each phase's least and most seconds over the ranks
    o.add("ranks", number(ranks_))
        .add("phases_least_over_ranks", least.inline_text())
        .add("phases_most_over_ranks", most.inline_text());
  return o.block_text(1);
}

}  // namespace winglbm
