// The command line of kite-replay (docs/replay.md) bound to its options.
#include "replay/options.hpp"

#include "service/cli_checks.hpp"

namespace kite::replay {

void add_replay_options(CLI::App& app, Options* o) {
  ReplayOptions* opt = &o->replay;

  app.add_option("file", opt->file, "MCAP recording")->required();
  app.add_option("--rate", opt->rate, "Speed factor (2: twice as fast)")
      ->check(kite::cli::finite_range(1e-3, 1e3))
      ->capture_default_str();
  app.add_option("--start", opt->start_s, "[s] start offset from the first message")
      ->check(kite::cli::finite_range(0.0, 1e7))
      ->capture_default_str();
  app.add_option("--end", opt->end_s, "[s] end offset from the first message (default: end)")
      ->check(kite::cli::finite_range(0.0, 1e7));
  app.add_option("--topics", opt->topics, "Topics to replay (default: all but the outputs)")
      ->delimiter(',');
  app.add_option("--remap", opt->remaps, "Publish topic FROM as TO (repeatable)")
      ->type_name("FROM=TO")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--lockstep", opt->lockstep, "One trigger input at a time, waiting for the outputs");
  app.add_option("--lockstep-output", opt->outputs,
                 "Output topic of the service under test (repeatable)")
      ->delimiter(',');
  app.add_option("--lockstep-trigger", opt->triggers,
                 "Input topics that each produce one output (default: periodic inputs)")
      ->delimiter(',');
  app.add_option("--lockstep-timeout-s", opt->lockstep_timeout_s, "[s] wait for one output")
      ->check(kite::cli::finite_range(1e-3, 3600.0))
      ->capture_default_str();
  app.add_option("--settle-us", opt->settle_us,
                 "[us] lockstep pause after a non-trigger input (after its ack if reliable)")
      ->check(CLI::Range(0, 10'000'000))
      ->capture_default_str();
  app.add_option("--out", opt->out, "Record the received outputs into this MCAP file");
  app.add_flag("--compare", opt->compare,
               "Compare the outputs with the recording (header.seq, all but publish_stamp_ns)");
  app.add_option("--compare-ignore", opt->compare_ignore,
                 "Member left out of --compare (wall-clock diagnostics), e.g. solver.solve_time_us")
      ->delimiter(',');
  app.add_option("--wait-match-s", opt->wait_match_s,
                 "[s] wait for readers/writers to match (default 2 timed, 10 lockstep)")
      ->check(kite::cli::finite_range(0.0, 3600.0));
  kite::svc::add_runtime_options(app, &o->rt);
  app.add_option("--timing-csv", o->timing_csv, "Write target/actual write times (timed mode)");
  app.add_option("--spin-us", opt->spin_us,
                 "[us] timed mode: sleep until this long before a write, then spin")
      ->check(CLI::Range(0, 1'000'000))
      ->capture_default_str();
  app.add_flag("--lenient", opt->lenient,
               "Replay over damage: skip damaged chunks and undecodable messages (counted "
               "in the log) instead of refusing the recording with exit 3");
}

}  // namespace kite::replay
