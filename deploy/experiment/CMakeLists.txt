# `clrvis experiment`: its methods, plan, job scheduler and progress, results, report,
# statistics and the break-even sweep
clrvis_library(clrvis_experiment
  SOURCES
    experiment_method.cc
    experiment_mode.cc
    experiment_plan.cc
    job_scheduler.cc
    job_progress.cc
    experiment_results.cc
    experiment_maps.cc
    experiment_report.cc
    experiment_stats.cc
    method_comparison.cc
    speed_up_interval.cc
    experiment_data.cc
    results_tables.cc
    table_cells.cc
    break_even_tables.cc
    quoted_numbers.cc
    human_time_tables.cc
    long_term_tables.cc
    agreement_tables.cc
    claims_table.cc
    map_tables.cc
    break_even.cc
    job_folder.cc
    plan_record.cc
    job_runner.cc
  DEPS clrvis_run OpenSSL::Crypto)
clrvis_test(experiment_report_test SOURCES experiment_report_test.cc experiment_stats_test.cc
  speed_up_interval_test.cc
  break_even_test.cc break_even_tables_test.cc results_tables_test.cc quoted_numbers_test.cc
  human_time_tables_test.cc long_term_tables_test.cc experiment_data_test.cc
  claims_table_test.cc agreement_tables_test.cc
  DEPS clrvis_experiment)
clrvis_test(experiment_plan_test SOURCES experiment_plan_test.cc job_scheduler_test.cc
  job_progress_test.cc experiment_results_test.cc experiment_maps_test.cc
  plan_record_test.cc DEPS clrvis_experiment)
