#include "LatticeBuilder.hpp"
#include "Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys.hpp"
#include <lib/high-precision/Constants.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <pkg/common/Sphere.hpp>
#include <stdexcept>

namespace yade {

YADE_PLUGIN((LatticeBuilder));

Body::id_t
LatticeBuilder::addSpheres(const std::vector<Real>& centres, Real radius, const shared_ptr<Material>& material, const std::vector<int>& groupMasks) const
{
	if (centres.size() % 3) throw std::invalid_argument("addSpheres: centres must hold 3 coordinates per sphere");
	if (not(radius > 0) or math::isinf(radius)) throw std::invalid_argument("addSpheres: radius must be > 0");
	if (not material) throw std::invalid_argument("addSpheres: material is None");
	const size_t n = centres.size() / 3;
	if (groupMasks.size() != n and groupMasks.size() != 1) throw std::invalid_argument("addSpheres: give one groupMask per sphere, or one for all");
	Scene*     scene  = Omega::instance().getScene().get();
	const Real volume = 4. / 3. * Mathr::PI * radius * radius * radius;
	const Real mass   = volume * material->density;
	Body::id_t first  = -1;
	for (size_t k = 0; k < n; k++) {
		auto body            = shared_ptr<Body>(new Body());
		auto sphere          = shared_ptr<Sphere>(new Sphere());
		sphere->radius       = radius;
		body->shape          = sphere;
		body->material       = material;
		body->state          = material->newAssocState();
		body->state->mass    = mass;
		body->state->inertia = Vector3r::Constant(0.4 * mass * radius * radius);
		body->state->pos = body->state->refPos = Vector3r(centres[3 * k], centres[3 * k + 1], centres[3 * k + 2]);
		body->groupMask                        = groupMasks.size() == 1 ? groupMasks[0] : groupMasks[k];
		body->setBounded(true);
		const Body::id_t id = scene->bodies->insert(body);
		if (k == 0) first = id;
	}
	return first;
}

long LatticeBuilder::addBonds(const std::vector<int>& ids1, const std::vector<int>& ids2, const shared_ptr<ParallelBondRole>& role) const
{
	if (ids1.size() != ids2.size()) throw std::invalid_argument("addBonds: ids1 and ids2 differ in length");
	if (not role) throw std::invalid_argument("addBonds: role is None");
	Scene*           scene = Omega::instance().getScene().get();
	InteractionLoop* loop  = nullptr;
	for (const auto& engine : scene->engines) {
		if ((loop = dynamic_cast<InteractionLoop*>(engine.get()))) break;
	}
	if (not loop) throw std::invalid_argument("addBonds: O.engines has no InteractionLoop");
	const auto nBodies = Body::id_t(scene->bodies->size());
	// As InteractionLoop::createExplicitInteraction, with the dispatchers looked up once.
	for (size_t k = 0; k < ids1.size(); k++) {
		if (ids1[k] < 0 or ids2[k] < 0 or ids1[k] >= nBodies or ids2[k] >= nBodies or ids1[k] == ids2[k])
			throw std::invalid_argument("addBonds: invalid pair " + std::to_string(ids1[k]) + ", " + std::to_string(ids2[k]));
		const auto& b1 = Body::byId(ids1[k], scene);
		const auto& b2 = Body::byId(ids2[k], scene);
		if (scene->interactions->found(ids1[k], ids2[k]))
			throw std::invalid_argument("addBonds: bodies " + std::to_string(ids1[k]) + " and " + std::to_string(ids2[k]) + " already interact");
		auto interaction = loop->geomDispatcher->explicitAction(b1, b2, /*force*/ true);
		loop->physDispatcher->explicitAction(b1->material, b2->material, interaction);
		interaction->iterMadeReal = scene->iter;
		scene->interactions->insert(interaction);
		Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys::bond(*interaction, role);
	}
	return long(ids1.size());
}

} // namespace yade
