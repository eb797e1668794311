#pragma once
// The parameters YAML of the host tools and the Jetson port: one file with the sections of
// PipelineParams (detector, tracker, map, route, mpc with its sections, camera), each key the
// name of a parameter struct's field, as docs/parameters.md lists them. Both directions walk the
// parameter tables (core/dodge/param/table.hpp). Absent keys keep their defaults; unknown
// keys, wrong types, values outside their declared range (non-finite ones outside ranges
// closed at infinity) and the derived fields the pipeline sets from camera are errors naming
// the file, line and key; after reading, each section is checked by its component's
// validate() and a rejected section is named. write_pipeline_params() writes every parameter,
// so its output is a complete defaults file that read_pipeline_params() reads back to
// identical structs.
#include <string>
#include <vector>

#include "dodge/pipeline/pipeline.hpp"

namespace dodge::params {

// Throws YamlError. `other_sections` are top-level keys another reader owns (dodge-onboard
// passes "onboard"); any other unknown key is still an error.
PipelineParams read_pipeline_params(const std::string& path,
                                    const std::vector<std::string>& other_sections = {});
// Throws std::runtime_error on I/O failure; the file appears complete or not at all.
void write_pipeline_params(const std::string& path, const PipelineParams& params);

}  // namespace dodge::params
