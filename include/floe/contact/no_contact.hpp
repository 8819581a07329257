// SPDX-License-Identifier: MIT
/// @file
/// No contact forces at all: the contact loop, the neighbour list and the tangential history
/// are compiled out of `simulation<Model>`.
#pragma once

#include <floe/concepts/contact_law.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/sphere3d.hpp>

namespace floe::contact {

struct no_contact {
    static constexpr bool enabled = false;
};

static_assert(ContactLaw<no_contact, disk2d<double>>);
static_assert(ContactLaw<no_contact, sphere3d<float>>);

} // namespace floe::contact
