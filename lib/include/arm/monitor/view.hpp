// The views of the samples: a table that fits a terminal's width (80 columns by default) for the
// live screen, and one record per servo and sample for everything else: plain key=value lines
// (stdout that is not a terminal), CSV and JSON Lines (--log). Values are physical, in the
// registry's units (deg, rpm, mA, %, V, degC); a quantity a model has not is left out of the
// plain line and the JSON, and empty in the CSV.
#pragma once

#include <span>
#include <string>

#include "arm/monitor/sample.hpp"

namespace arm::monitor {

//! What the table's first line says about the run.
struct RunStatus {
    std::string port;
    int baud = 0;          //!< [bit/s]
    double rate_hz = 0;    //!< asked for [Hz]
    double achieved_hz = 0;
    std::int64_t samples = 0;  //!< refreshes taken
    std::int64_t missed = 0;   //!< refreshes skipped: the bus took longer than a period
    Nanos t = 0;               //!< since the start [ns]
};

//! Quantity `i` of a sample as text: the physical value with the quantity's decimals, or the
//! raw number for a unit without a factor (moving); "" when absent.
std::string quantity_text(const WatchPlan& plan, const Sample& sample, size_t i);
//! The unit symbol of quantity `i` on the first plan that has it ("" for none, or no plan).
std::string quantity_unit(std::span<const WatchPlan> plans, size_t i);
//! What the servo reports as wrong (fault_text), "no reply" / the problem (printable_text) when
//! it did not answer, "none" when all is well.
std::string errors_text(const WatchPlan& plan, const Sample& sample);

//! The live screen: a status line, the column titles and one row per servo, every line at most
//! `width` columns (the errors column is cut to fit first, then the row, a cut ending in '~').
std::string table_view(const RunStatus& status, std::span<const WatchPlan> plans, std::span<const Sample> samples,
                       int width = 80);

//! "t_ms=... id=1 model=XM430-W350 state=ok position=180.00 deg ... errors=none".
std::string plain_line(const WatchPlan& plan, const Sample& sample);
//! The CSV header for these plans: t_ms,id,model,state, then each quantity as name[unit],
//! then errors.
std::string csv_header(std::span<const WatchPlan> plans);
std::string csv_row(const WatchPlan& plan, const Sample& sample);
//! One JSON object: t_ms, id, model, state, each quantity present as {"raw":N,"value":X,"unit":U},
//! errors.
std::string json_line(const WatchPlan& plan, const Sample& sample);

}  // namespace arm::monitor
