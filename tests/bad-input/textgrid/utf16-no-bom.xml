<PHONEME time="0.5" textgrid="utf16-no-bom.TextGrid"/>
