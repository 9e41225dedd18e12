add_library(lrfcal_features
  internal/features.cc
)
target_link_libraries(lrfcal_features PUBLIC lrfcal_core)
