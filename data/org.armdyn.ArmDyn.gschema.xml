<?xml version="1.0" encoding="UTF-8"?>
<!-- Preferences of the ArmDyn application (ui/ad-settings.h names the keys). -->
<schemalist gettext-domain="armdyn">
  <enum id="org.armdyn.ArmDyn.AngleUnit">
    <value nick="degrees" value="0"/>
    <value nick="radians" value="1"/>
  </enum>
  <enum id="org.armdyn.ArmDyn.LengthUnit">
    <value nick="centimetres" value="0"/>
    <value nick="millimetres" value="1"/>
    <value nick="metres" value="2"/>
  </enum>

  <schema id="org.armdyn.ArmDyn" path="/org/armdyn/ArmDyn/">
    <key name="angle-unit" enum="org.armdyn.ArmDyn.AngleUnit">
      <default>'degrees'</default>
      <summary>Unit of joint angles on screen</summary>
      <description>Joint angles are computed in radians; this only changes how they are shown and printed.</description>
    </key>
    <key name="length-unit" enum="org.armdyn.ArmDyn.LengthUnit">
      <default>'centimetres'</default>
      <summary>Unit of lengths and of the workspace on screen</summary>
      <description>Lengths are computed in metres; this only changes how they are shown and printed. Reconstruction errors are always shown in millimetres.</description>
    </key>
    <key name="cutoff-hz" type="d">
      <range min="1.0" max="30.0"/>
      <default>15.0</default>
      <summary>Default smoothing cut-off frequency (Hz)</summary>
      <description>Cut-off frequency proposed for the smoothing of new analyses; the paper uses 15 Hz at 60 frames per second.</description>
    </key>
    <key name="workshop-name" type="s">
      <default>''</default>
      <summary>Workshop name in the report header</summary>
      <description>Name of the adaptation workshop printed at the top of every report page.</description>
    </key>
    <key name="workshop-address" type="s">
      <default>''</default>
      <summary>Workshop address in the report header</summary>
      <description>Postal address of the workshop printed under its name in reports; it may hold several lines.</description>
    </key>
    <key name="workshop-logo" type="s">
      <default>''</default>
      <summary>Workshop logo in the report header</summary>
      <description>Path of a PNG or SVG image printed in the report header; empty for none.</description>
    </key>
    <key name="last-technician" type="s">
      <default>''</default>
      <summary>Technician of the last new session</summary>
      <description>Name typed in the Technician field of the last session created; the New Session form proposes it.</description>
    </key>
    <key name="recent-databases" type="as">
      <default>[]</default>
      <summary>Recently opened databases</summary>
      <description>Paths of the database files opened last, the most recent first.</description>
    </key>
    <key name="first-run" type="b">
      <default>true</default>
      <summary>First run</summary>
      <description>True until a database has been opened once; the first run offers the demo database.</description>
    </key>
    <key name="last-export-folder" type="s">
      <default>''</default>
      <summary>Folder of the last exported report</summary>
      <description>Folder in which the last report was exported as PDF; Export PDF… opens in it when it still exists, else in the folder of the session's latest report, else in Documents.</description>
    </key>
    <key name="window-width" type="i">
      <default>1120</default>
      <summary>Window width</summary>
      <description>Width of the main window in pixels when it was last closed.</description>
    </key>
    <key name="window-height" type="i">
      <default>720</default>
      <summary>Window height</summary>
      <description>Height of the main window in pixels when it was last closed.</description>
    </key>
    <key name="window-maximized" type="b">
      <default>false</default>
      <summary>Window maximized</summary>
      <description>Whether the main window was maximized when it was last closed.</description>
    </key>
  </schema>
</schemalist>
