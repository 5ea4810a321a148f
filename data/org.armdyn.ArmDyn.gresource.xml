<?xml version="1.0" encoding="UTF-8"?>
<!-- Resources of the armdyn application, compiled into the ui library. -->
<gresources>
  <gresource prefix="/org/armdyn/ArmDyn">
    <file compressed="true" preprocess="xml-stripblanks">ui/ad-window.ui</file>
    <file compressed="true" preprocess="xml-stripblanks">ui/ad-patient-list.ui</file>
    <file compressed="true" preprocess="xml-stripblanks">ui/ad-patient-page.ui</file>
    <file compressed="true" preprocess="xml-stripblanks">ui/ad-patient-dialog.ui</file>
    <file compressed="true" preprocess="xml-stripblanks">ui/ad-session-dialog.ui</file>
    <file compressed="true" preprocess="xml-stripblanks">ui/ad-session-page.ui</file>
    <file compressed="true" preprocess="xml-stripblanks">ui/ad-preferences.ui</file>
    <file compressed="true" preprocess="xml-stripblanks">ui/ad-worker-bar.ui</file>
    <file compressed="true" preprocess="xml-stripblanks">gtk/help-overlay.ui</file>
    <file compressed="true">ui/style.css</file>
    <file compressed="true" alias="icons/scalable/apps/org.armdyn.ArmDyn.svg">icons/hicolor/scalable/apps/org.armdyn.ArmDyn.svg</file>
  </gresource>
</gresources>
