// SceneRegistrationOptions::check, the method names and the JSON report.
#include <cmath>

#include "objscan/core/error.h"
#include "objscan/scene/scene_registration.h"

namespace objscan::scene {

const char* to_string(GlobalMethod method) { return method == GlobalMethod::kFgr ? "fgr" : "ransac"; }

GlobalMethod parse_global_method(const std::string& name) {
  if (name == "ransac") return GlobalMethod::kRansac;
  if (name == "fgr") return GlobalMethod::kFgr;
  throw InvalidArgument("global registration method must be ransac or fgr, got '" + name + "'");
}

namespace {
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

void SceneRegistrationOptions::check() const {
  require(positive(voxel_size), "SceneRegistrationOptions.voxel_size must be > 0, got {}", voxel_size);
  require(positive(normal_radius_factor), "SceneRegistrationOptions.normal_radius_factor must be > 0, got {}",
          normal_radius_factor);
  require(normal_max_nn >= 3, "SceneRegistrationOptions.normal_max_nn must be >= 3, got {}", normal_max_nn);
  require(positive(fpfh_radius_factor), "SceneRegistrationOptions.fpfh_radius_factor must be > 0, got {}",
          fpfh_radius_factor);
  require(fpfh_max_nn >= 2, "SceneRegistrationOptions.fpfh_max_nn must be >= 2, got {}", fpfh_max_nn);
  require(positive(distance_factor), "SceneRegistrationOptions.distance_factor must be > 0, got {}", distance_factor);
  require(adjacent_icp_iterations >= 1, "SceneRegistrationOptions.adjacent_icp_iterations must be >= 1, got {}",
          adjacent_icp_iterations);
  require(ransac_n == 3 || ransac_n == 4, "SceneRegistrationOptions.ransac_n must be 3 or 4, got {}", ransac_n);
  require(ransac_edge_length_similarity > 0 && ransac_edge_length_similarity <= 1,
          "SceneRegistrationOptions.ransac_edge_length_similarity must be in (0, 1], got {}",
          ransac_edge_length_similarity);
  require(ransac_max_iterations >= 1, "SceneRegistrationOptions.ransac_max_iterations must be >= 1, got {}",
          ransac_max_iterations);
  require(ransac_confidence > 0 && ransac_confidence < 1,
          "SceneRegistrationOptions.ransac_confidence must be in (0, 1), got {}", ransac_confidence);
  require(loop_icp_iterations >= 0, "SceneRegistrationOptions.loop_icp_iterations must be >= 0, got {}",
          loop_icp_iterations);
  require(std::isfinite(min_information_ratio) && min_information_ratio >= 0,
          "SceneRegistrationOptions.min_information_ratio must be >= 0, got {}", min_information_ratio);
  require(min_loop_fitness >= 0 && min_loop_fitness <= 1,
          "SceneRegistrationOptions.min_loop_fitness must be in [0, 1], got {}", min_loop_fitness);
  require(max_pair_gap >= 0, "SceneRegistrationOptions.max_pair_gap must be >= 0, got {}", max_pair_gap);
  require(positive(preference_loop_closure), "SceneRegistrationOptions.preference_loop_closure must be > 0, got {}",
          preference_loop_closure);
  require(edge_prune_threshold >= 0 && edge_prune_threshold <= 1,
          "SceneRegistrationOptions.edge_prune_threshold must be in [0, 1], got {}", edge_prune_threshold);
  lm.check();
  require(!refine_voxel_factors.empty(), "SceneRegistrationOptions.refine_voxel_factors must not be empty");
  require(refine_iterations.size() == refine_voxel_factors.size(),
          "SceneRegistrationOptions.refine_iterations must have one entry per refine_voxel_factors entry ({}), got {}",
          refine_voxel_factors.size(), refine_iterations.size());
  for (double f : refine_voxel_factors)
    require(positive(f), "SceneRegistrationOptions.refine_voxel_factors entries must be > 0, got {}", f);
  for (int it : refine_iterations)
    require(it >= 1, "SceneRegistrationOptions.refine_iterations entries must be >= 1, got {}", it);
}

nlohmann::json to_json(const SceneRegistrationOptions& o) {
  const char* icp = o.icp_method == registration::IcpMethod::kColored        ? "colored"
                    : o.icp_method == registration::IcpMethod::kPointToPlane ? "point-to-plane"
                                                                            : "point-to-point";
  return {{"voxel_size", o.voxel_size},
          {"global_method", to_string(o.global_method)},
          {"normal_radius_factor", o.normal_radius_factor},
          {"normal_max_nn", o.normal_max_nn},
          {"fpfh_radius_factor", o.fpfh_radius_factor},
          {"fpfh_max_nn", o.fpfh_max_nn},
          {"distance_factor", o.distance_factor},
          {"icp_method", icp},
          {"adjacent_icp_iterations", o.adjacent_icp_iterations},
          {"ransac_n", o.ransac_n},
          {"ransac_mutual_filter", o.ransac_mutual_filter},
          {"ransac_edge_length_similarity", o.ransac_edge_length_similarity},
          {"ransac_max_iterations", o.ransac_max_iterations},
          {"ransac_confidence", o.ransac_confidence},
          {"loop_icp_iterations", o.loop_icp_iterations},
          {"min_information_ratio", o.min_information_ratio},
          {"min_loop_fitness", o.min_loop_fitness},
          {"max_pair_gap", o.max_pair_gap},
          {"preference_loop_closure", o.preference_loop_closure},
          {"edge_prune_threshold", o.edge_prune_threshold},
          {"lm",
           {{"max_iterations", o.lm.max_iterations},
            {"min_relative_decrease", o.lm.min_relative_decrease},
            {"min_step", o.lm.min_step},
            {"initial_lambda", o.lm.initial_lambda},
            {"max_lambda", o.lm.max_lambda},
            {"fixed_node", o.lm.fixed_node}}},
          {"refine_voxel_factors", o.refine_voxel_factors},
          {"refine_iterations", o.refine_iterations},
          {"seed", o.seed}};
}

nlohmann::json SceneRegistrationResult::to_json() const {
  nlohmann::json pj = nlohmann::json::array();
  int accepted = 0, pruned = 0, loops = 0;
  for (const PairRegistration& p : pairs) {
    accepted += p.accepted;
    pruned += p.pruned;
    loops += p.accepted && !p.pruned && !p.adjacent;
    pj.push_back({{"source", p.source},
                  {"target", p.target},
                  {"adjacent", p.adjacent},
                  {"across_lost_border", p.across_lost_border},
                  {"method", p.method},
                  {"accepted", p.accepted},
                  {"pruned", p.pruned},
                  {"confidence", p.confidence},
                  {"fitness", p.result.fitness},
                  {"inlier_rmse", p.result.inlier_rmse},
                  {"inliers", p.result.inliers},
                  {"iterations", p.result.iterations},
                  {"information_zz", p.information(5, 5)},
                  {"rejected_because", p.rejected_because},
                  {"seconds", p.seconds}});
  }
  nlohmann::json unplaced = nlohmann::json::array();
  for (std::size_t f = 0; f < placed.size(); ++f)
    if (!placed[f]) unplaced.push_back(f);
  return {{"fragments", graph.nodes.size()},
          {"unplaced", unplaced},
          {"pairs_tried", pairs.size()},
          {"accepted", accepted},
          {"pruned", pruned},
          {"loop_closures_kept", loops},
          {"edges", graph.edges.size()},
          {"line_process_weight", optimisation.line_process_weight},
          {"objective_before", optimisation.first.initial_objective},
          {"objective_after", optimisation.second.iterations > 0 ? optimisation.second.final_objective
                                                                  : optimisation.first.final_objective},
          {"seconds", {{"preprocess", preprocess_seconds}, {"pairs", pairs_seconds}, {"optimise", optimise_seconds}}},
          {"pairs", pj}};
}

}  // namespace objscan::scene
