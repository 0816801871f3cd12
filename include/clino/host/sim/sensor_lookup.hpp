// `--sensor NAME`: the part's models by name: "ideal", a part of the sensor database
// (clino/host/sensors, data/sensors/*.json) or the path of one part's JSON file.
#pragma once

#include <string>
#include <vector>

#include "clino/host/sensors/sensor_database.hpp"
#include "clino/host/sim/parts.hpp"

namespace clino::host::sim {

// The simulator's reading of a database part (the one adapter between the loader's type and
// PartFigures): the typical value of each figure, else its max (noted), per-range LSBs, the
// listed ODR nearest 50 Hz (the note's tables use 50 Hz), the noise density from an RMS in a
// bandwidth when only that is printed (noted), the VRE test level from its condition, and
// the optional quadratic offset tempco (zero_g_tempco_quadratic_mg_per_degc2, mg/degC^2).
PartFigures figures_from_database(const SensorPart& part);

// "ideal" and the database's part names.
std::vector<std::string> known_sensor_names();

// "ideal" (case-insensitive): the perfect part of ideal_sensor(), which has no figures.
bool names_ideal_sensor(const std::string& name);

// The figures of the named database part (case-insensitive) or of a part file, as
// find_sensor() reads them (not "ideal"). Throws as find_sensor().
PartFigures find_part_figures(const std::string& name);

// The models of the named part (case-insensitive) or of a part file. Throws UsageError
// naming the known sensors for an unknown name, InputError for a broken database.
SensorSet find_sensor(const std::string& name, const PartOptions& options);

}  // namespace clino::host::sim
