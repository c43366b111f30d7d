#pragma once
// Agreement between two partitions of the same items (labels are arbitrary non-negative ints).
//  - Adjusted Rand index (Hubert & Arabie 1985): 1 for identical partitions, about 0 for
//    chance; when both partitions are trivial in the same way (one cluster, or all singletons)
//    it is 1, as in scikit-learn.
//  - Normalised mutual information with the arithmetic-mean normalisation,
//    I(U, V) / ((H(U) + H(V)) / 2) (scikit-learn's default); 1 when both entropies are 0.
//  - Variation of information (Meila 2007), H(U) + H(V) - 2 I(U, V), in nats; 0 when identical.

#include <vector>

namespace fbm {

struct PartitionAgreement {
  double adjusted_rand_index = 0.0;
  double normalized_mutual_information = 0.0;
  double variation_of_information = 0.0;  // nats
};

// a and b have the same length (FBM_CHECK); an empty input gives ARI = NMI = 1, VI = 0.
PartitionAgreement ComparePartitions(const std::vector<int>& a, const std::vector<int>& b);

}  // namespace fbm
