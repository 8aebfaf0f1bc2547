// Mitsuba's own upgrade of old scenes (the XSLT stylesheets data/schema/upgrade_0.3.0.xsl,
// upgrade_0.4.0.xsl and upgrade_0.5.0.xsl that Mitsuba 0.6 applies to a scene of an older
// version), done on the parsed tree so that the loader reads one 0.x dialect:
//  - before 0.3.0: lookAt given as ox..uz attributes, lambertian -> diffuse, microfacet ->
//    roughplastic, roughmetal -> roughconductor, roughglass -> roughdielectric, mirror ->
//    chrome conductor, composite -> mixturebsdf, exrtexture / ldrtexture -> bitmap, alphaB ->
//    alpha, ward alphaX / alphaY -> alphaU / alphaV, sphere inverted -> flipNormals, cylinder
//    p1 / p2 -> p0 / p1, checkerboard brightColor / darkColor -> color0 / color1, a shape
//    without bsdf gets a diffuse one; diffuseAmount / specularAmount (which the stylesheet
//    turns into scale textures) are refused, naming the line;
//  - before 0.4.0: camera -> sensor (mapSmallerSide -> fovAxis, the toWorld handedness fix
//    scale x = -1), luminaire -> emitter (intensity -> radiance for area / constant,
//    irradiance for directional), exrfilm -> hdrfilm, pngfilm -> ldrfilm, film alpha ->
//    pixelFormat, focusDepth -> focusDistance, intensityScale / densityMultiplier -> scale,
//    blackbody multiplier -> scale, sampler depth -> dimension, luminaireSamples ->
//    emitterSamples, errctrl -> adaptive;
//  - before 0.5.0: bump -> bumpmap.
// Scenes of version 0.5.0 and later are left as they are.
#pragma once

#include "scenes/mitsuba/xml_nodes.h"

namespace pg::mitsuba {

// Applies the upgrades the document's version needs (all of its nodes, includes spliced in)
// and notes in document.warnings which ones ran. Throws SceneError for what it cannot upgrade.
void upgradeLegacyScene(XmlDocument& document);

}  // namespace pg::mitsuba
