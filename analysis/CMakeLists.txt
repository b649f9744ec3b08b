# talus_analysis: measurements on particle state and bond lists (docs/measurements.md). The pure pieces
# (clusters ... fits) take plain arrays; recorder.cpp is the one bridge to the engine.
add_library(talus_analysis STATIC
  analysis_params.cpp   # the parameter table of AnalysisParams (YAML / --set)
  clusters.cpp          # union-find, contact clusters, bond clusters
  front_runout.cpp      # main mass, front, runout, deposit height
  fragments.cpp         # fragment counts, largest fragment, fine fraction eps
  near_pairs.cpp        # pairs within a gap by binning (for the near-contact variant)
  grain_size_phi.cpp    # F(s) and Phi = A/A0 (the axis convention lives here)
  energy_budget.cpp     # closure of the energy budget
  sampling.cpp          # log + linear sample schedule
  fits.cpp              # eta0(a) power laws, eta/eta0 = alpha + beta Phi^gamma (Eigen LM)
  recorder.cpp)         # CollapseRecorder: the Observer that fills a RunResult
target_include_directories(talus_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(talus_analysis PUBLIC talus_engine Eigen3::Eigen)
