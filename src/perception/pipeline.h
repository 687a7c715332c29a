// The whole perception stage on a dataset folder: pick the segmenter and labeller the folder
// supports, fuse every frame into the object map, fit the envelopes.
#pragma once

#include <memory>
#include <string>

#include "perception/dataset_reader.h"
#include "perception/labeller.h"
#include "perception/map_envelopes.h"
#include "perception/object_map.h"
#include "perception/segmenter.h"

namespace semsafe::perception {

struct PipelineOptions {
  MapperConfig mapper;
  EnvelopeOptions envelopes;
  bool skip_bad_frames = false;   // false: a bad frame stops the run; true: skipped with a warning
};

struct DatasetInputs {
  std::unique_ptr<Segmenter> segmenter;
  std::unique_ptr<Labeller> labeller;
  std::string description;        // e.g. "seg images + objects.json (simulation ground truth)"
};

// masks/ (external segmenter) takes precedence; else seg images with objects.json (simulation);
// throws DatasetError when the folder has neither.
DatasetInputs default_inputs(const RgbdDataset& dataset);

MapResult map_dataset(const RgbdDataset& dataset, const Segmenter& segmenter, const Labeller& labeller,
                      const PipelineOptions& options = {});
MapResult map_dataset(const RgbdDataset& dataset, const PipelineOptions& options = {});

}  // namespace semsafe::perception
