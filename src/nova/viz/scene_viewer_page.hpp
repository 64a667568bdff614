#pragma once
// The viewer page of scene_viewer.cpp: HTML, CSS and JS in one document with two placeholders,
// @TITLE@ (escaped text) and @DATA@ (the scene's JSON, scene_json()).

namespace nova {

const char* scene_viewer_page();

}  // namespace nova
