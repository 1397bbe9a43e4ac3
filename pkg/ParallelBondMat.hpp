// Material of particles joined by parallel bonds.
#pragma once

#include <pkg/common/ElastMat.hpp>

namespace yade {

class ParallelBondMat : public FrictMat {
public:
	virtual ~ParallelBondMat() = default;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(ParallelBondMat,FrictMat,
		"Material of particles joined by parallel bonds (:yref:`ParallelBondPhys`). The bond itself is described by its :yref:`ParallelBondRole`; "
		"this material's :yref:`young<ElastMat.young>` [Pa], :yref:`poisson<ElastMat.poisson>` [-] and :yref:`frictionAngle<FrictMat.frictionAngle>` [rad] define the frictional contact of crack faces that touch after their bond broke, "
		"as in :yref:`Ip2_FrictMat_FrictMat_FrictPhys` ($k_n=2E_1R_1E_2R_2/(E_1R_1+E_2R_2)$, $k_s=\\nu k_n$), and :yref:`density<Material.density>` [kg/m³] the particles' mass.",
		/* no attributes of its own */,
		createIndex();
	);
	// clang-format on
	REGISTER_CLASS_INDEX(ParallelBondMat, FrictMat);
};
REGISTER_SERIALIZABLE(ParallelBondMat);

} // namespace yade
