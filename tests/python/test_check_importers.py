"""The verdicts of packaging/check_importers.py on logs and result files captured from the importers
(tests/python/data/importers/README.md says from which runs). The importers themselves are not
here: CI cannot fetch them, so the script runs by hand."""

import os

import pytest

import check_importers as ci

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "importers")


def log(name):
    with open(os.path.join(DATA, name)) as f:
        return f.read()


def result(name):
    return ci.read_result(os.path.join(DATA, name))


def decide(importer, name, exit_status, result_file, stop_time):
    return ci.decide(ci.IMPORTERS[importer], exit_status, False, log(name),
                     result(result_file) if result_file else None, stop_time)


def test_omsimulator_fmi3_ssp_that_records_no_row_fails_with_its_error_summary():
    verdict = decide("omsimulator", "omsimulator-ssp-fmi3-excerpt.log", 0, "omsimulator-ssp-fmi3-result.csv", 93.0)
    assert verdict.kind == ci.FAILED
    assert verdict.detail.startswith("the result file holds no row; 372016 errors, the first: ")
    assert "fmi3GetFloat64: nValues = 1, but the 1 variable(s) asked for hold 7 value(s)" in verdict.detail


def test_omsimulator_error_summary_counts_the_lines_it_stopped_printing():
    # The excerpt keeps 21 error lines of the run; its closing summary counts all of them.
    text = log("omsimulator-controller-fmi3-excerpt.log")
    assert text.count("error:") < 40020
    count, first = ci.omsimulator_errors(text)
    assert count == 40020
    assert first.startswith("error: [fmi3logger] [fmi3Error] logStatusError: fmi3GetFloat64")


def test_omsimulator_fmi2_ssp_that_flies_93_s_without_errors_is_clean():
    run = result("omsimulator-ssp-fmi2-result-last-row.csv")
    assert run.rows == 1 and run.last_time == 93.0 and run.finite
    verdict = decide("omsimulator", "omsimulator-ssp-fmi2.log", 0, "omsimulator-ssp-fmi2-result-last-row.csv", 93.0)
    assert verdict == ci.Verdict(ci.CLEAN)


def test_omsimulator_fmi3_ssp_with_an_algebraic_loop_note_and_no_error_is_clean():
    verdict = decide("omsimulator", "omsimulator-ssp-fmi3-clean.log", 0,
                     "omsimulator-ssp-fmi3-clean-result-last-row.csv", 93.0)
    assert verdict == ci.Verdict(ci.CLEAN)


def test_a_flight_that_ends_before_the_stop_time_fails():
    verdict = decide("omsimulator", "omsimulator-ssp-fmi2.log", 0, "omsimulator-ssp-fmi2-result-last-row.csv", 100.0)
    assert verdict.kind == ci.FAILED and verdict.detail == "the result stops at t = 93 s of 100 s"


def test_compliance_checker_clean_summary_is_clean():
    assert ci.fmucheck_errors(log("fmucheck-clean.log")) == (0, "")
    verdict = decide("fmucheck", "fmucheck-clean.log", 0, "fmusim-controller-fmi3-result-first-last-rows.csv", 10.0)
    assert verdict == ci.Verdict(ci.CLEAN)


def test_compliance_checker_refusing_fmi3_fails_with_its_fatal_message(tmp_path):
    # It exits 1 and leaves an empty result file (as here); the verdict comes from the file.
    count, first = ci.fmucheck_errors(log("fmucheck-fmi3-refused.log"))
    assert count == 3
    assert first == "[FATAL][FMIXML] This version of FMI standard is not supported (fmiVersion=3.0)"
    empty = tmp_path / "result.csv"
    empty.write_text("")
    verdict = ci.decide(ci.IMPORTERS["fmucheck"], 1, False, log("fmucheck-fmi3-refused.log"),
                        ci.read_result(str(empty)), 10.0)
    assert verdict.kind == ci.FAILED
    assert verdict.detail.startswith("the result file holds no row; 3 errors, the first: [FATAL][FMIXML]")


def test_compliance_checker_counts_the_fmu_s_own_error_and_the_stopped_simulation():
    count, first = ci.fmucheck_errors(log("fmucheck-nan-input.log"))
    assert count == 2  # the FMU's refusal and the checker's fatal stop; its summary says 1 Error(s)
    assert first.startswith("[FMU][logStatusError][FMU status:Error] fmi2SetReal: u1 = NaN")
    verdict = decide("fmucheck", "fmucheck-nan-input.log", 1, "fmucheck-nan-input-result.csv", 10.0)
    assert verdict.kind == ci.FAILED
    assert verdict.detail.startswith("the result stops at t = 0 s of 10 s; 2 errors, the first: [FMU]")


def test_fmusim_refusal_fails_on_its_exit_status_with_the_fmu_s_message():
    verdict = decide("fmusim", "fmusim-start-value-refused.log", 3, None, 10.0)
    assert verdict == ci.Verdict(
        ci.FAILED, "exit status 3; 1 error, the first: [Error] fmi3SetFloat64: Jx = -1.0: must be in [1e-6, 100.0]")


def test_fmi_sim_refusing_a_description_fails_with_its_error_line():
    verdict = decide("fmi-sim", "fmi-sim-fmi3-unit-refused.log", 1, None, 10.0)
    assert verdict == ci.Verdict(
        ci.FAILED, 'exit status 1; 1 error, the first: Error: unknown field "unit" in element "FmiFloat64"')


def test_fmi_sim_progress_lines_are_no_errors():
    assert ci.fmi_sim_errors(log("fmi-sim-clean-excerpt.log")) == (0, "")


def test_fmusim_array_cells_are_read_and_checked_for_finite_values():
    run = result("fmusim-controller-fmi3-result-first-last-rows.csv")
    assert run.rows == 2 and run.last_time == 10.0 and run.finite
    assert run.last["beta_pitch"] == "0 0 0 1 0 0 0"
    assert ci.decide(ci.IMPORTERS["fmusim"], 0, False, "", run, 10.0) == ci.Verdict(ci.CLEAN)
    assert not ci._finite("0 0 nan 1") and not ci._finite("inf") and ci._finite("") and ci._finite("true")


def test_a_result_with_a_non_finite_value_fails(tmp_path):
    # The captured fmusim result with one element of the last row's beta_pitch made NaN: our FMUs
    # refuse to produce one, so no importer's result holds one to capture.
    with open(os.path.join(DATA, "fmusim-controller-fmi3-result-first-last-rows.csv")) as f:
        text = f.read()
    assert "0 0 0 1 0 0 0" in text
    poisoned = tmp_path / "result.csv"
    poisoned.write_text(text.replace("0 0 0 1 0 0 0", "0 0 0 nan 0 0 0", 1))
    run = ci.read_result(str(poisoned))
    assert run.rows == 2 and not run.finite
    assert ci.decide(ci.IMPORTERS["fmusim"], 0, False, "", run, 10.0) == ci.Verdict(
        ci.FAILED, "non-finite values in the result")


def test_a_run_that_times_out_fails_whatever_it_left():
    complete = result("fmusim-controller-fmi3-result-first-last-rows.csv")
    verdict = ci.decide(ci.IMPORTERS["fmusim"], -9, True, "", complete, 10.0)
    assert verdict == ci.Verdict(ci.FAILED, "timed out")


def test_a_missing_result_file_fails():
    assert ci.read_result(os.path.join(DATA, "no-such-result.csv")) is None
    assert ci.decide(ci.IMPORTERS["omsimulator"], 0, False, "", None, 10.0) == ci.Verdict(ci.FAILED, "no result file")


def runs_of(importer, **files):
    return [ci.Run(importer, name, ci.Verdict(ci.CLEAN), result(data) if data else None)
            for name, data in files.items()]


def test_final_estimates_of_the_2_0_and_3_0_flights_are_compared_to_the_printed_digits():
    same = runs_of("omsimulator", **{"PaperExperiment.ssp": "omsimulator-ssp-fmi2-result-last-row.csv",
                                     "PaperExperiment-fmi3.ssp": "omsimulator-ssp-fmi3-clean-result-last-row.csv"})
    assert ci.compare_estimates(same) == [
        "- OMSimulator, `PaperExperiment.ssp` and `PaperExperiment-fmi3.ssp` end on "
        "alpha_hat_pitch = 33.2976916353, alpha_hat_roll = 33.2903208508: the same to the printed digits."]
    # fmusim's controller alone ends on its start value 25: a different last digit shows both.
    different = runs_of("omsimulator",
                        **{"PaperExperiment.ssp": "omsimulator-ssp-fmi2-result-last-row.csv",
                           "PaperExperiment-fmi3.ssp": "fmusim-controller-fmi3-result-first-last-rows.csv"})
    assert ci.compare_estimates(different) == [
        "- OMSimulator, `PaperExperiment.ssp` and `PaperExperiment-fmi3.ssp` end on "
        "alpha_hat_pitch = 33.2976916353 / 25, alpha_hat_roll = 33.2903208508 / 25: **different**."]
    empty = runs_of("omsimulator", **{"PaperExperiment.ssp": "omsimulator-ssp-fmi2-result-last-row.csv",
                                      "PaperExperiment-fmi3.ssp": "omsimulator-ssp-fmi3-result.csv"})
    assert ci.compare_estimates(empty) == [
        "- OMSimulator: `PaperExperiment.ssp` ends on alpha_hat_pitch = 33.2976916353, alpha_hat_roll = "
        "33.2903208508; no final 1/J estimate from `PaperExperiment-fmi3.ssp`, nothing to compare."]


def test_the_table_is_written_between_the_markers_only(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(f"before\n{ci.BEGIN}\nold table\n{ci.END}\nafter\n")
    ci.write_between_markers(str(page), f"{ci.BEGIN}\nnew table\n{ci.END}")
    assert page.read_text() == f"before\n{ci.BEGIN}\nnew table\n{ci.END}\nafter\n"
    page.write_text("no markers\n")
    with pytest.raises(SystemExit):
        ci.write_between_markers(str(page), "x")


def test_both_pages_carry_the_markers():
    for path in (ci.README, ci.BOOK):
        with open(path) as f:
            text = f.read()
        assert text.count(ci.BEGIN) == 1 and text.count(ci.END) == 1, path


def test_the_command_line_refuses_no_importer_and_a_path_that_is_not_executable(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        ci.main([])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        ci.main(["--fmusim", str(tmp_path / "fmusim")])
    assert e.value.code == 2 and "is not an executable" in capsys.readouterr().err


def test_an_ssp_runs_for_the_stop_time_of_its_default_experiment():
    from conftest import DIST

    assert ci.ssp_stop_time(os.path.join(DIST, "PaperExperiment.ssp")) == 93.0
    assert ci.ssp_stop_time(os.path.join(DIST, "PaperExperiment-fmi3.ssp")) == 93.0
