<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metadata (https://www.freedesktop.org/software/appstream/docs/): what software
     centres show. Checked by `appstreamcli validate` in the packaging test. -->
<component type="desktop-application">
  <id>org.rotafold.Rotafold</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>Rotafold</name>
  <summary>Design the folding motion of curved-crease origami</summary>
  <description>
    <p>
      Rotafold designs and inspects the folding motion of rotationally symmetric curved-crease
      origami: the origami sphere and its relatives, such as lamp shades, bowls and cups.
    </p>
    <p>
      Each segment's folded shape follows analytically from the fold angle and torsion along its
      curved crease, as a ruled surface that is developable by construction; its pose is
      optimised to meet its rotated neighbours. A motion is a list of key frames from flat to
      finished with interpolated frames between, and every frame is measured:
    </p>
    <ul>
      <li>quad flatness, angle sums and isometry of the paper</li>
      <li>the gaps between neighbouring segments</li>
      <li>ruling crossings and collisions between segments</li>
    </ul>
    <p>
      Rotafold can propose a whole motion from the flat and final states alone, and exports the
      crease pattern at 1:1 for printing (PDF, SVG), meshes (OBJ, PLY, STL, glTF), FOLD files,
      animations and the metrics of every frame. A command-line tool does the same without a
      display.
    </p>
  </description>
  <launchable type="desktop-id">org.rotafold.Rotafold.desktop</launchable>
  <provides>
    <binary>rotafold</binary>
    <binary>rotafold-cli</binary>
    <mediatype>application/x-rotafold-project</mediatype>
  </provides>
  <categories>
    <category>Graphics</category>
    <category>3DGraphics</category>
    <category>Engineering</category>
  </categories>
  <keywords>
    <keyword>origami</keyword>
    <keyword>curved crease</keyword>
    <keyword>folding</keyword>
    <keyword>developable surface</keyword>
  </keywords>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-16">
      <description>
        <p>First release: analytic segment shapes, key-frame motions, per-frame metrics, motion
        generation, exports and the command-line tool.</p>
      </description>
    </release>
  </releases>
</component>
